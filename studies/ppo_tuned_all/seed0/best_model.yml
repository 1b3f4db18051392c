final_error_m: 0.21156353310390794
timesteps: 200000
