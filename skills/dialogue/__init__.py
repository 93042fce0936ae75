"""Dialogue with people: asking for facts and understanding misheard answers."""
