"""The page in headless Chromium, served by a real uvicorn from create_app()."""
