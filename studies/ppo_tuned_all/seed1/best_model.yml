final_error_m: 0.15562593768745436
timesteps: 150000
