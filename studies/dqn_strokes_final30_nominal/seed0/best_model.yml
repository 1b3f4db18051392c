final_error_m: 0.7509363740721731
timesteps: 10000
