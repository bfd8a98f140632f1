"""Sentence reconstruction on synthetic word lists (no model)."""

from __future__ import annotations

from services.asr.sentences import Word, ends_sentence, normalise_text, split_sentences

R = 16000


def ws(*items: tuple[str, float, float]) -> list[Word]:
    return [Word(t, int(a * R), int(b * R), 0.9) for t, a, b in items]


def seq(text: str, start: float = 0.0, dur: float = 0.3, gap: float = 0.05) -> list[Word]:
    out, t = [], start
    for w in text.split():
        out.append(Word(" " + w, int(t * R), int((t + dur) * R), 0.8))
        t += dur + gap
    return out


def test_two_sentences_in_one_segment_are_split_at_terminal_punctuation():
    s = split_sentences(seq("Can you hear me? Please sit down."))
    assert [x.text for x in s] == ["Can you hear me?", "Please sit down."]
    assert all(x.is_complete() for x in s)
    assert s[0].end <= s[1].start


def test_sentence_spread_over_segments_is_one_sentence_when_words_are_joined():
    first = seq("I am going to", 0.0)
    second = seq("press on your tummy.", 3.0)
    s = split_sentences(first)
    assert len(s) == 1 and not s[0].is_complete()
    merged = split_sentences(s[0].words + second)
    assert [x.text for x in merged] == ["I am going to press on your tummy."]
    assert merged[0].start == first[0].start and merged[0].end == second[-1].end


def test_abbreviations_and_decimals_do_not_end_a_sentence():
    assert not ends_sentence(" Dr.")
    assert not ends_sentence(" e.g.")
    assert not ends_sentence(" 3.")
    assert ends_sentence(" now.")
    assert ends_sentence(' "okay?"')
    s = split_sentences(seq("Dr. Smith will see you now. Thanks!"))
    assert [x.text for x in s] == ["Dr. Smith will see you now.", "Thanks!"]


def test_run_on_is_split_at_its_longest_pause():
    a = seq("we will start with your blood pressure and then", 0.0)
    b = seq("we will look at your knee and your ankle later", a[-1].end / R + 0.8)
    s = split_sentences(a + b, max_words=12)
    assert len(s) == 2
    assert s[0].words == a and s[1].words == b


def test_run_on_without_pause_is_split_at_a_comma_near_the_middle():
    w = seq("first we check your pulse, then your temperature, then we listen to your lungs and heart")
    s = split_sentences(w, max_words=10, min_gap_s=0.3)
    assert len(s) >= 2
    assert s[0].text.endswith(",")
    assert sum(len(x.words) for x in s) == len(w)
    assert all(len(x.words) <= 10 for x in s)


def test_run_on_longer_than_max_seconds_is_split():
    w = seq("one two three four five six seven eight", dur=1.0, gap=0.1)
    s = split_sentences(w, max_words=100, max_s=4.0)
    assert all((x.end - x.start) / R <= 4.0 for x in s)
    assert [v for x in s for v in x.words] == w


def test_confidence_is_mean_word_probability_in_unit_range():
    w = [Word(" yes", 0, 10, 0.5), Word(" please.", 10, 20, 1.5)]
    s = split_sentences(w)
    assert s[0].confidence == 0.75


def test_empty_words_are_skipped_and_text_is_normalised():
    w = ws((" Hello", 0, 0.2), ("  ", 0.2, 0.3), (" ,", 0.3, 0.4), (" there.", 0.4, 0.6))
    s = split_sentences(w)
    assert len(s) == 1 and s[0].text == "Hello, there."
    assert normalise_text("  a   b  ?") == "a b?"
    assert split_sentences([]) == []


def test_a_lower_case_start_continues_a_sentence():
    from services.asr.sentences import continues

    assert continues(" ask not") and continues(' "and then')
    assert not continues(" Ask") and not continues(" I") and not continues(" 42")


def test_a_speaker_restarting_after_an_ellipsis_stays_one_sentence():
    assert not ends_sentence(" I...") and not ends_sentence(" I\u2026")
    first = seq("Can I...", 0.0)
    s = split_sentences(first)
    assert len(s) == 1 and not s[0].is_complete()
    merged = split_sentences(s[0].words + seq("can I check your name, please?", 1.5))
    assert len(merged) == 1 and merged[0].text.endswith("please?") and merged[0].text.startswith("Can I")


def test_politeness_tags_are_tails_and_consent_words_are_not():
    from services.asr.sentences import is_tail

    assert is_tail(" Please!") and is_tail("Thank you.") and is_tail(" For me, please.")
    assert not is_tail("Okay?") and not is_tail("Is that alright?") and not is_tail("Please sit down.")


def test_a_tail_is_joined_with_a_comma_and_a_question_stays_a_question():
    from services.asr.sentences import attach_tails, join_tail

    q = split_sentences(seq("Can I check your date of birth?"))[0]
    t = split_sentences(seq("Please!", 2.5))[0]
    joined = join_tail(q, t)
    assert joined.text == "Can I check your date of birth, please?"
    assert joined.start == q.start and joined.end == t.end
    s = split_sentences(seq("Sit down.") + seq("thank you!", 1.0))
    assert [x.text for x in attach_tails(s, max_gap=R)] == ["Sit down, thank you!"]
    far = split_sentences(seq("Sit down.") + seq("Thank you.", 3.0))
    assert [x.text for x in attach_tails(far, max_gap=R)] == ["Sit down.", "Thank you."]
    other = split_sentences(seq("Sit down.") + seq("Okay?", 1.0))
    assert len(attach_tails(other, max_gap=R)) == 2
