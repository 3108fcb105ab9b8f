"""propnoise.acoustics"""
