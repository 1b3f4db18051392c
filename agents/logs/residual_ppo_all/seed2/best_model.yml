final_error_m: 0.08442149393643363
timesteps: 16384
