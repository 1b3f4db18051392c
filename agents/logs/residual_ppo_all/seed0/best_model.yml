final_error_m: 0.12142248336025377
timesteps: 8192
