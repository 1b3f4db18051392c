final_error_m: 0.7795473956671101
timesteps: 1600000
