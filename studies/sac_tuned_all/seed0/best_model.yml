final_error_m: 0.5835091251058597
timesteps: 100000
