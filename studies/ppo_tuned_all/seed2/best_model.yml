final_error_m: 0.42452338389101324
timesteps: 200000
