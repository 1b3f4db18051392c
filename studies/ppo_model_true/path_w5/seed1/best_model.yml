final_error_m: 2.633698000250628
timesteps: 250112
