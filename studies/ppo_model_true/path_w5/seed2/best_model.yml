final_error_m: 2.9715770903603724
timesteps: 250112
