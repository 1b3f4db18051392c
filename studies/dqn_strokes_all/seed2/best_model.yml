final_error_m: 0.0384505906528016
timesteps: 170000
