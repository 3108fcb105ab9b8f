"""propnoise.cases"""
