"""One module per validation check; each exposes CHECK (a vtap_validate.registry.Check)."""
