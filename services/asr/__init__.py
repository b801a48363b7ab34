"""Speech service: audio chunks in, partial and final transcripts out."""
