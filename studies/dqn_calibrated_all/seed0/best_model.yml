final_error_m: 0.09984088126480473
timesteps: 180000
