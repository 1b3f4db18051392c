final_error_m: 0.0340335991388368
timesteps: 24576
