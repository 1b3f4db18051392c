final_error_m: 0.06149782977801712
timesteps: 24576
