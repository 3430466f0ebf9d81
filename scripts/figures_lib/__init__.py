# SPDX-License-Identifier: GPL-3.0-or-later
"""Helpers of scripts/figures: inputs, pictures, G-code reading."""
