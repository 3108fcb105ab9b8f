"""propnoise.bemt"""
