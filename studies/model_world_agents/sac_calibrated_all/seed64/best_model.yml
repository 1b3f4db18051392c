final_error_m: 0.04838676338316726
timesteps: 400000
