"""The UI service's API, one ``APIRouter`` per resource, each included from ``create_app()``."""
