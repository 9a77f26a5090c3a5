# Tests labelled 'sim'.
