final_error_m: 0.3240048027313531
timesteps: 800000
