final_error_m: 0.05816985976284352
timesteps: 16384
