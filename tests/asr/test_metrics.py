from services.asr.metrics import norm_words, wer


def test_wer_counts_substitutions_insertions_deletions():
    assert wer("take a deep breath", "take a deep breath.") == 0.0
    assert wer("take a deep breath", "take deep breaths now") == 0.75
    assert wer("", "") == 0.0 and wer("", "x") == 1.0
    assert norm_words("Is it OKAY, Dr. Lee?") == ["is", "it", "ok", "dr", "lee"]
