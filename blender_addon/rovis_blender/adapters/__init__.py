"""Thin Blender adapters: they turn the bpy-free logic's results into Blender data."""
