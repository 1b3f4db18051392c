final_error_m: 0.3086526494762617
timesteps: 10000
