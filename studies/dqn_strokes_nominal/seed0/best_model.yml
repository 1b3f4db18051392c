final_error_m: 0.03546319357878556
timesteps: 180000
