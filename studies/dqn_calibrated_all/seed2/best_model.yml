final_error_m: 0.068826697374707
timesteps: 100000
