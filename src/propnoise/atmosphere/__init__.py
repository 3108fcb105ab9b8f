"""propnoise.atmosphere"""
