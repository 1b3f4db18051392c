final_error_m: 0.051911945608599595
timesteps: 8192
