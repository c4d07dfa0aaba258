"""Tray inputs: records, generators, named standard profiles, synthetic stand-ins, the shipped configs and inputs by name."""
