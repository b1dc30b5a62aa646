"""pysmooth"""
