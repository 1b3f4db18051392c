final_error_m: 0.11067665154825654
timesteps: 200000
