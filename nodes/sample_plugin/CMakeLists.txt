# sample plugin (built later)
