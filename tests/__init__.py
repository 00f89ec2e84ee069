"""rotlib test suite (a package, so that tests/conftest.py and tests/test_site/conftest.py do not clash)."""
