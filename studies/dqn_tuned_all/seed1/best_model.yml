final_error_m: 0.08677043771876293
timesteps: 30000
