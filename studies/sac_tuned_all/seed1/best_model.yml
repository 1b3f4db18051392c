final_error_m: 0.9533793278652031
timesteps: 50000
