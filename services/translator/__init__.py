"""Translator service: plain English to W2W tokens with a small seq2seq model trained here."""
