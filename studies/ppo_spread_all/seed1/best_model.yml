final_error_m: 0.5703275522861846
timesteps: 100000
