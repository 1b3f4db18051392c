final_error_m: 0.0443319755927552
timesteps: 4096
