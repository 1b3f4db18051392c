final_error_m: 0.09133376708823301
timesteps: 8192
