final_error_m: 0.05602923865837137
timesteps: 6144
