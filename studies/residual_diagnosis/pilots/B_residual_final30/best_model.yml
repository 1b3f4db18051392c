final_error_m: 0.052731872972615536
timesteps: 6144
