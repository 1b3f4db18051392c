final_error_m: 0.03410344001680395
timesteps: 0
