final_error_m: 0.33686590981003633
timesteps: 50000
