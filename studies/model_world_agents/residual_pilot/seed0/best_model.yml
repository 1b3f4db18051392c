final_error_m: 0.022447549579130602
timesteps: 0
