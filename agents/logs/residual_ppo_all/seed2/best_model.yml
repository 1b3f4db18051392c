final_error_m: 0.2088791892312893
timesteps: 8192
