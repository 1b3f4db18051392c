final_error_m: 0.07106387439040353
timesteps: 400000
