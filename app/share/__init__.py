"""Sharing what the window shows without the window: animations (MP4, GIF) and a web page.

Headless like the figures: frames come from the builders of :mod:`app.scene` rendered by
:class:`app.figures.render.OffscreenRenderer`; nothing here imports Qt or the GUI.
"""
