final_error_m: 0.09313384117897404
timesteps: 70000
