final_error_m: 0.04395706071620416
timesteps: 12288
