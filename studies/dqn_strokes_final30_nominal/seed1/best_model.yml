final_error_m: 0.10640760318795114
timesteps: 30000
