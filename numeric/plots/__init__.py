"""The figures (matplotlib, headless): ``figures`` for the document's curves, ``rings`` for users' point sets.

Nothing is imported here, so that matplotlib loads only when a figure is drawn.
"""
