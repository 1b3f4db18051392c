final_error_m: 0.04492407238263587
timesteps: 4096
