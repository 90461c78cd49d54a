"""A seeded mutation fuzzer over every loader and the core API (see campaign.py)."""
