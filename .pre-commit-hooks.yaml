# pre-commit hooks of whitenoise-verify (docs/ci.md, "A pre-commit hook").
# pre-commit installs this repository into an environment of its own and runs pytest there on
# the staged claims files that match `files` (override it in your .pre-commit-config.yaml);
# the pytest plugin collects a TOML file named on the command line as a claims file.
- id: whitenoise-verify-claims
  name: whitenoise-verify claims
  description: "Check whitenoise-verify claims files: a changed verdict or exact set fails the commit."
  entry: pytest -q -p no:cacheprovider
  language: python
  additional_dependencies: ["pytest>=8"]
  files: ^proofs/.*\.toml$
