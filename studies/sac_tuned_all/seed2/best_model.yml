final_error_m: 0.40029707374906975
timesteps: 100000
