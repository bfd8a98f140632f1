"""Compositional parts for breadth (our own words): symptoms, body parts, medicines,
tests and the frames that combine them into questions, explanations, plans and
treatment directions. Used by trainset.py."""
from __future__ import annotations

SYMPTOMS = ["chest pain", "the headache", "your cough", "the rash", "the swelling", "the dizziness", "the tiredness",
            "the back pain", "the tummy pain", "the diarrhoea", "the nausea", "the numbness", "the tingling",
            "the shortness of breath", "the sore throat", "the fever", "the itching", "the palpitations",
            "the joint pain", "the stiffness", "the heartburn", "the bleeding", "the discharge", "your mood",
            "the weakness", "the ringing in your ears", "the blurred vision", "the low back pain", "the knee pain"]
BODY = ["knee", "shoulder", "ankle", "wrist", "hip", "elbow", "neck", "lower back", "chest", "tummy", "foot", "hand",
        "left arm", "right leg", "throat", "ear", "eye", "skin", "head", "toe", "thumb", "jaw"]
TIMES = ["this week", "in the last month", "since the weekend", "over the past few days", "recently", "at night",
         "in the mornings", "after meals", "when you're at work", "since the fall", "for a while now", "lately"]
MEDS = ["metformin", "lisinopril", "amlodipine", "omeprazole", "atorvastatin", "ramipril", "sertraline", "ibuprofen",
        "paracetamol", "naproxen", "prednisolone", "amoxicillin", "levothyroxine", "the water tablet", "the inhaler",
        "the steroid cream", "the eye drops", "the nasal spray", "the blood thinner", "the vitamin d", "insulin"]
DOSES = ["250 milligrams", "ten milligrams", "twenty milligrams", "forty milligrams", "one tablet", "two puffs",
         "a small amount", "two drops", "half a tablet", "one capsule", "five mls"]
FREQS = ["twice a day", "once a day", "every morning", "at night", "three times a day", "with meals",
         "every eight hours", "before bed", "as needed for pain", "once a week"]
TESTS = ["a blood test", "an x ray", "an mri", "a ct scan", "an ultrasound", "an ecg", "a urine test", "a swab",
         "a chest x ray", "some bloods", "a cholesterol check", "a thyroid test", "an echo", "a stool sample",
         "a sleep study", "a lung function test", "a referral to cardiology", "physio", "a follow up"]
CONDITIONS_DX = ["a chest infection", "a viral illness", "a urine infection", "a muscle strain", "a migraine",
                 "reflux", "anxiety", "a sprain", "tendonitis", "irritable bowel", "eczema", "asthma", "gout",
                 "high blood pressure", "type two diabetes", "a trapped nerve", "a kidney stone", "sinusitis"]

Q_FRAMES = [
    "how long have you had {s}?", "has {s} got any worse {t}?", "is {s} there all the time?",
    "what makes {s} better?", "what makes {s} worse?", "does {s} wake you up at night?", "when did {s} start?",
    "have you had {s} before?", "how bad is {s} out of ten?", "does {s} come and go?", "has anything helped {s}?",
    "is {s} affecting your sleep?", "and {s}, has that changed {t}?", "any pain in your {b} {t}?",
    "have you hurt your {b} before?", "is your {b} swollen?", "does your {b} feel stiff {t}?",
    "have you noticed any redness around your {b}?", "is the {b} warm to touch?", "did you injure the {b} playing sport?",
    "which {b} is it?", "does the pain in your {b} go down your leg?", "have you had any trouble with your {b} {t}?",
    "are you still taking the {m}?", "how are you getting on with the {m}?", "any side effects from the {m}?",
    "did the {m} help at all?", "when did you last take the {m}?", "who prescribed the {m}?",
    "have you had {x} before?", "when was your last {x}?", "did you manage to get {x} done?",
    "how often {t} has {s} bothered you?", "what were you doing when {s} started?", "is {s} worse {t}?",
]
EXPLAIN_FRAMES = [
    "i think this is most likely {d}", "it sounds like {d} to me", "this could be {d}", "the most likely cause is {d}",
    "{d} is really common", "we see {d} a lot", "it doesn't look like {d}", "i'm not worried that this is {d}",
    "the {m} should help with {s}", "the {m} can upset your stomach", "the {m} takes a week or two to work",
    "{x} will tell us a bit more", "{x} came back normal", "the results of {x} were reassuring",
    "your {b} looks a little swollen", "there's some tenderness over the {b}", "your {b} moves well",
    "{s} should settle in a few days", "{s} is probably from {d}", "a lot of people get {s} with {d}",
    "so the plan is {x} and then we'll see", "it might be worth thinking about {x} later on",
    "the good news is {x} was fine", "a brace will help support your {b}", "the {m} will help reduce the swelling",
    "some people find the {m} works better at night", "we may look at {x} if it doesn't settle",
    "if it doesn't improve, we might think about {x}", "if {s} carries on, we could consider {x}",
]
PLAN_FRAMES = [
    "i'm going to order {x}", "i'll arrange {x} for you", "we'll get {x} done", "i'm going to send you for {x}",
    "i'll prescribe some {m}", "i'm going to increase the {m}", "we'll stop the {m} for now", "i'm going to refer you for {x}",
    "i'll write to your gp about the {m}", "i'm just going to examine your {b}", "i'm going to have a feel of your {b}",
    "i'll take a look at your {b}", "let me have a look at your {b}", "now i'm going to check your {b}",
    "we're going to do {x} today", "i'd like to get {x}", "i want to get {x} to rule out {d}",
    "i'll see you again after {x}", "we'll talk about the results of {x} next time", "i'll call you when {x} is back",
]
TREAT_FRAMES_C = [
    "i want you to continue the {m} {dose} {f}", "i'd like you to take the {m} {dose} {f}", "take the {m} {dose} {f}",
    "keep taking the {m} {f}", "please continue on the {m}", "i want you to stop the {m} for a week",
    "use {dose} of the {m} {f}", "you should take the {m} {f}", "start the {m} {dose} {f}",
    "go ahead and increase the {m} to {dose} {f}", "i'd like you to cut the {m} down to {dose}",
    "make sure you take the {m} {f}", "carry on with the {m} {dose} {f}", "so take {dose} of {m} {f}",
    "i want you to keep a record of your {s}", "i want you to rest the {b} for a few days",
    "keep the {b} elevated when you can", "put some ice on the {b} {f}", "i need you to book {x} at reception",
    "i want you to get {x} done before you leave", "call me if {s} gets any worse", "come back in two weeks after {x}",
    "if {s} comes back, i want you to call the office", "try to keep the {b} moving gently",
]

# -- round three: longer, messier NEITHER talk and preambles -------------------
PREAMBLES = ["okay thank you for explaining all that", "right, that's really helpful", "okay, great, thanks",
             "so, um, from what you've said", "alright, i've got all that written down", "okay, lovely",
             "that's fine, no problem", "okay so, just to recap a little", "right, thanks for bearing with me",
             "good, okay", "alright then, moving on", "okay, i hear you", "sure, that makes sense"]
SUMMARIES = ["so just to summarise, you've had {s} {t} and it's getting worse",
             "so you've been taking the {m} and it hasn't really helped", "okay, so you live with your partner",
             "so {s} started {t}, and you've also noticed {s2}", "and you said {s} is worse {t}",
             "so no history of {d} in the family", "right, so you've never had {x} before",
             "okay, so you work from home mostly", "so you stopped the {m} about a week ago"]
TRANSITIONS = ["let's talk about your medications", "okay, moving on to your family history", "now a few questions about {s}",
               "let's go back to {s} for a second", "okay, i'm just going to write that down", "let me just make a note of that",
               "i'll just type that into the system", "so the next thing i want to ask about is {s}",
               "let's turn to your social history", "okay, so now some general questions"]
FINDINGS = ["on exam, there's some tenderness over the {b}", "your {b} has a full range of movement",
            "there's no swelling around the {b}", "the {b} looks a bit red and warm", "your pulse is regular",
            "your lungs sound clear on both sides", "there's a soft murmur but nothing new", "reflexes are normal",
            "your tummy is soft and not tender", "i can feel a small lump in the {b}", "no rash that i can see",
            "the {b} is tender when i press on it", "sensation is normal in both feet"]
SOFT_PLANS = ["if it doesn't get better, we can try {x}", "we might think about the {m} later on",
              "we could look at {x} if things don't settle", "there's the option of {x} down the line",
              "the physio can help with your {b}", "we'll see how you go with the {m}", "we can review it in a month",
              "hopefully the {m} will help with {s}", "i'll leave the {m} as it is for now",
              "you can get the {m} over the counter", "you can always ring us if you're worried",
              "some people do find {x} helpful", "we may need to increase the {m} at some point"]
EXAM_NARRATED = ["and {a}, and does that hurt?", "{a} for me, does that bother you?", "go ahead and {a}, any pain there?",
                 "now {a}, and tell me if it's sore", "i'm going to hold your {b}, and i want you to {a}",
                 "okay i'll press here, {a}", "{a}, okay, and now relax", "just {a} while i check your {b}"]
PARENT_DIRECTIVES = ["give him half a teaspoon of the syrup at night", "make sure she drinks plenty of fluids",
                     "keep him off school until the rash settles", "bring her back if the fever goes up again",
                     "sit him up when he's coughing", "give her the drops twice a day", "put the cream on his knees",
                     "keep an eye on his temperature tonight"]
CONSENT_EXTRA = ["if you're fine with it, i would like to {p}", "so if that's alright, i'd like to {p}",
                 "okay if we carry on and {p}?", "are you comfortable with me going ahead?",
                 "i'd like to {p}, would that be all right with you?", "before i {p}, is that okay?",
                 "i'm going to need to {p}, are you okay with that?", "so what i'd like to do, if you agree, is {p}",
                 "thanks, so with your okay, i'll {p} now", "if you're alright with it, i'll {p}"]
