final_error_m: 0.06169135053474549
timesteps: 180000
