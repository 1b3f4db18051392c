final_error_m: 0.032125188846325974
timesteps: 6144
