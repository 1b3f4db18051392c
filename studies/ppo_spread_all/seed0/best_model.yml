final_error_m: 0.5938581502492659
timesteps: 100000
