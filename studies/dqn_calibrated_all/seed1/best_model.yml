final_error_m: 0.09189223714261716
timesteps: 200000
