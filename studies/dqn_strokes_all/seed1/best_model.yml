final_error_m: 0.15024101416836508
timesteps: 150000
