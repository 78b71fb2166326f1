"""Recipes: the YAML language, its loading with file:line:column errors, and its compiler."""
