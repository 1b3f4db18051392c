final_error_m: 0.0386355000646086
timesteps: 3000064
