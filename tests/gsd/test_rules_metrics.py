"""Pure parts: rules on the guidelines' own examples, text normalisation, metrics, TSV reading."""
from __future__ import annotations

import pytest

from services.gsd import rules
from services.gsd.evaluate import bootstrap_ci, metrics
from services.gsd.tsv import TsvError, read_labelled

GUIDELINE_EXAMPLES = [
    ("Would it be alright if I pressed on your tummy?", "CONSENT"),
    ("May I take a look at that rash?", "CONSENT"),
    ("I'd like to feel the glands in your neck, if you're comfortable with that.", "CONSENT"),
    ("Are you happy for me to refer you to the clinic?", "CONSENT"),
    ("Yes, go ahead.", "CONSENT"),
    ("Does that make sense?", "NEITHER"),
    ("Could I get your address?", "NEITHER"),
    ("Breathe in slowly through your nose.", "INSTRUCTION"),
    ("Lie back on the couch.", "INSTRUCTION"),
    ("Follow my finger with your eyes.", "INSTRUCTION"),
    ("Take one tablet twice a day with food.", "INSTRUCTION"),
    ("Point to where it hurts the most.", "INSTRUCTION"),
    ("Can you grip my hand?", "INSTRUCTION"),
    ("Would you mind rolling onto your side?", "INSTRUCTION"),
    ("Does it hurt when you climb stairs?", "NEITHER"),
    ("What makes the pain worse?", "NEITHER"),
    ("I'm going to listen to your chest", "NEITHER"),
    ("Smoking is bad for your lungs", "NEITHER"),
    ("Computer, open the last scan", "NEITHER"),
    ("Is it OK if I get you to lie down?", "CONSENT"),
    ("Could you lie down for me, please?", "INSTRUCTION"),
]


@pytest.mark.parametrize("text, label", GUIDELINE_EXAMPLES)
def test_rules_label_the_guidelines_examples(text, label):
    assert rules.RulesBackend().classify(text).label == label


# forms the v3 rules learnt from our hand-written set (data/written), each with its look-alike
LOOK_ALIKES = [
    ("ok if i take a look at that toe?", "CONSENT"),
    ("you don't mind me having a look at your feet, do you?", "CONSENT"),
    ("Would you like me to ring your son and explain?", "CONSENT"),
    ("Do you want me to go over any of that again?", "NEITHER"),
    ("Yes, you can examine my tummy.", "CONSENT"),
    ("No, OK, that's fine.", "NEITHER"),
    ("Can I drive after the operation?", "NEITHER"),
    ("Can I just double-check, how much do you drink a week?", "NEITHER"),
    ("if it gets worse just give us a call", "INSTRUCTION"),
    ("did you call an ambulance when it started?", "NEITHER"),
    ("So let's take a deep breath.", "INSTRUCTION"),
    ("Let's take a look at your blood results.", "NEITHER"),
    ("and the other side", "INSTRUCTION"),
    ("Sleep is really important for your mood.", "NEITHER"),
    ("You should isolate for a week.", "INSTRUCTION"),
    ("You should be fine by Friday.", "NEITHER"),
    ("They said to take two in the morning, didn't they?", "NEITHER"),
    ("Can you walk without pain at the moment?", "NEITHER"),
    ("I'd like you to tell me a bit about the pain.", "NEITHER"),
    ("Stop dictation.", "NEITHER"),
    ("Have a good rest of your day.", "NEITHER"),
    ("Have sips of water until six in the morning.", "INSTRUCTION"),
]

# forms v4-v8 learnt (written sets 3 and 4, then the blind-labelled dev2-dev4), each beside a look-alike it must leave alone
LOOK_ALIKES_V4 = [
    ("You'll need to come back to the clinic on Tuesday.", "INSTRUCTION"),  # the clitic form never matched
    ("you'll need to get some bloods done next week", "INSTRUCTION"),
    ("how many steps can you manage before you have to sit down", "NEITHER"),
    ("Lie on your tummy with your arms by your sides.", "INSTRUCTION"),
    ("hold on a sec, let me find the form", "NEITHER"),
    ("right so, stand, stand up without using your arms", "INSTRUCTION"),
    ("No fever, no cough, nothing like that?", "NEITHER"),
    ("Tell me when you can feel the buzzing stop.", "INSTRUCTION"),
    ("Tell me when the pain first started.", "NEITHER"),
    ("so what you'll want to do is take the first one tonight", "INSTRUCTION"),
    ("if your sugar goes low, have a glass of orange juice", "INSTRUCTION"),
    ("if it's getting worse, are you finding it hard to sleep?", "NEITHER"),
    ("Fine by me, you can have a look.", "CONSENT"),
    ("Sure, happy for you to send it to the hospital.", "CONSENT"),
    ("okay you can get dressed and take a seat", "INSTRUCTION"),
    ("She'll need a quick swab of her throat, is that alright with you?", "CONSENT"),
    ("i'll call the ward and let them know you're coming", "NEITHER"),
    ("put that down as intermittent rather than constant", "NEITHER"),
    ("Show me the palm of your hand.", "INSTRUCTION"),
    ("show me the chest x-ray from march", "NEITHER"),
    ("Blow out hard like you're blowing out candles on a birthday cake.", "INSTRUCTION"),
    # v5: forms real transcript sentences showed (dev2), checked on the sentences they change
    ("What can I do for you this afternoon?", "NEITHER"),
    ("Can I take a quick look at your throat?", "CONSENT"),
    ("okay if you press just here does that hurt", "NEITHER"),
    ("okay if i press just here?", "CONSENT"),
    ("would that be alright with you?", "CONSENT"),
    ("Is that OK?", "CONSENT"),  # v22: a bare one asks agreement (8 of 10 on the dev splits, two blind labellers)
    ("is that okay", "NEITHER"),  # no question mark: a comfort check as our written sets use it
    ("if you'll just breathe in and out through your mouth", "INSTRUCTION"),
    ("i really want you to cut down on the salt", "INSTRUCTION"),
    ("so can i get you to roll onto your left side?", "INSTRUCTION"),
    ("use my standard knee exam template", "NEITHER"),
    ("out of ten, where would you put the pain today?", "NEITHER"),
    ("can you wiggle your toes okay?", "NEITHER"),
    ("can you wiggle your toes for me?", "INSTRUCTION"),
    # v6: forms dev3 showed (sampled by what v5 said, so mostly its false alarms)
    ("And you may need a course of steroids for this.", "NEITHER"),
    ("Yes, you may.", "CONSENT"),
    ("please do give us a ring if it gets any worse", "INSTRUCTION"),
    ("No, go ahead.", "NEITHER"),
    ("It's fine to keep taking the paracetamol.", "NEITHER"),
    ("Is it okay to examine your tummy now?", "CONSENT"),
    ("if you want, we can talk about the other options next time", "NEITHER"),
    ("if you're happy to pop in on thursday, book it at the desk", "INSTRUCTION"),
    ("do your knees feel stiff in the morning?", "NEITHER"),
    ("do the exercises twice a day", "INSTRUCTION"),
    ("so, say last week, were you sleeping any better?", "NEITHER"),
    ("Lie back, for me?", "INSTRUCTION"),
    ("and exercise makes it better?", "NEITHER"),
    ("follow-up in three months.", "NEITHER"),
    ("rest and ice will help with the swelling", "NEITHER"),
    ("let's get you booked in for an x-ray", "NEITHER"),
    ("let's get you up on the couch", "INSTRUCTION"),
    ("what score would you give the pain?", "NEITHER"),
    # v7: forms dev4 showed (mostly directions v6 missed)
    ("yeah, you can take two of them three times a day", "INSTRUCTION"),
    ("Yeah, you can record it.", "CONSENT"),
    ("if it gets worse you should see the er straight away", "INSTRUCTION"),
    ("you should have the results back by friday", "NEITHER"),
    ("we'll ask you to stay at home for the next week", "INSTRUCTION"),
    ("i certainly want you to ring me if the pain comes back", "INSTRUCTION"),
    ("if you had to score it, what number would you give it?", "NEITHER"),
    ("Well, thank you again.", "NEITHER"),
    ("please use my knee exam template", "NEITHER"),
    ("i don't think you'll need to come back for this one", "NEITHER"),
    ("you can get a fungal infection from damp socks", "NEITHER"),
    # v8: the clinician's own look with "I'll" dropped, a topic named before its question
    ("just take a quick listen to your chest", "NEITHER"),
    ("just take a look at the leaflet when you get home", "INSTRUCTION"),
    ("go ahead and do a quick exam of your knee here", "NEITHER"),
    ("cough, okay, is it a dry one or a wet one?", "NEITHER"),
    # v9: dev5
    ("okay, how about if you stand up on your toes", "INSTRUCTION"),
    ("and how about if you press on it, does that hurt?", "NEITHER"),
    ("it's really important that you keep the dressing dry", "INSTRUCTION"),
    ("you do also want to make sure you finish the course", "INSTRUCTION"),
    # v10: dev6
    ("and see if you can touch your nose with your finger", "INSTRUCTION"),
    ("i would still like you to get the mole checked by your gp", "INSTRUCTION"),
    ("if you wanna hop up onto the couch for me", "INSTRUCTION"),
    ("let me go ahead and take a quick peek at the ankle", "NEITHER"),
    ("they'll tell you what you need to do next", "NEITHER"),
    ("so i'm going to test your strength now push against my hand for me", "INSTRUCTION"),
    # v11: dev7 (drawn where the rules and a MiniLM-only model disagree)
    ("in the interim, increase the spray to twice a day", "INSTRUCTION"),
    ("i'll check your pulse, breathe normally", "INSTRUCTION"),
    ("have you sit up straight for me", "INSTRUCTION"),
    ("have any nausea or vomiting?", "NEITHER"),
    ("don't remember exactly", "NEITHER"),
    ("please don't be alarmed by the noise", "NEITHER"),
    ("please note that the patient declined the flu shot", "NEITHER"),
    ("could you start by telling me what's been going on?", "NEITHER"),
    ("the main thing is to drink plenty of fluids", "INSTRUCTION"),
    ("you shouldn't lift anything heavy for a week", "INSTRUCTION"),
    ("but you can carry on with the cream for now", "INSTRUCTION"),
    ("i would just avoid dairy for a few days", "INSTRUCTION"),
    ("if i can get you to turn your head to the left", "INSTRUCTION"),
    ("and when does the tightness, come on?", "NEITHER"),
    ("rest and ice helps most sprains", "NEITHER"),
    ("dry cough, okay.", "NEITHER"),
    ("what i'd suggest is you take the tablet at night", "INSTRUCTION"),
    ("it's best that you rest that ankle for a week", "INSTRUCTION"),
    # v12: dev8 (drawn like dev7). A bare "does that sound okay?" follows a proposal and asks agreement: labellers
    # who read the context said so 8 times to 3 on the dev splits (a bare "is that ok?" splits them 4 to 4)
    ("does that sound okay?", "CONSENT"),
    ("i'll refer you to the physio, does that sound good?", "CONSENT"),
    ("if you want to, we can take a swab today", "CONSENT"),
    ("let's get you booked in for the injection if that works for you", "CONSENT"),
    ("on your way out, stop at the front desk to book the scan", "INSTRUCTION"),
    ("now, in the morning, rinse your mouth after the inhaler", "INSTRUCTION"),
    ("i wanna get you to lift your leg up off the bed", "INSTRUCTION"),
    ("i don't want you driving until the review", "INSTRUCTION"),
    ("what i would suggest is, trying the gel first", "INSTRUCTION"),
    ("it's worth taking a couple of days off work", "INSTRUCTION"),
    ("are you able to bend that knee for me", "INSTRUCTION"),
    ("rest of the abdomen is soft", "NEITHER"),
    ("come and go, mostly in the evenings", "NEITHER"),
    ("also keep in mind that the clinic is shut on fridays", "NEITHER"),
    ("she was told to stop the aspirin before the op", "NEITHER"),
    ("please make the following changes to the plan", "NEITHER"),
    # v13: dev9 (drawn like dev7, plus the rules' own INSTRUCTION and CONSENT answers)
    ("so let us discuss the options for your knee", "NEITHER"),
    ("please let us know if the rash spreads", "INSTRUCTION"),
    ("don't need to worry about that one", "NEITHER"),
    ("so try not to worry about the result", "NEITHER"),
    ("have a listen to your back, have a feel of your tummy", "NEITHER"),
    ("and look at your labs from last week", "NEITHER"),
    ("you know, carry on with the stretches at home", "INSTRUCTION"),
    ("you can certainly take them together", "INSTRUCTION"),
    ("i'd probably advise you taking the rest of the week off", "INSTRUCTION"),
    ("the best course of action is, you book in with the practice nurse", "INSTRUCTION"),
    ("we're probably going to have to call an ambulance for you", "NEITHER"),
    ("i'm just gonna check out your ears and your throat, okay?", "CONSENT"),
    # v14: dev10 (drawn by keywords, like test2: the rules had missed 19 of its 32 directions)
    ("no running for now, avoid the stairs if you can", "INSTRUCTION"),
    ("if you could palpate just under your ribs there", "INSTRUCTION"),
    ("i'm gonna just get you to lift both arms", "INSTRUCTION"),
    ("so to start, i'm going to have you do something for me", "INSTRUCTION"),
    ("if it's still sore next week come back and see me", "INSTRUCTION"),
    ("i'll come back and see you after lunch", "NEITHER"),
    ("i really need you to come back if the swelling spreads", "INSTRUCTION"),
    ("i really need you to be honest with me about the drinking", "NEITHER"),
    ("you still need to finish the antibiotics", "INSTRUCTION"),
    ("so, i would take the paracetamol regularly", "INSTRUCTION"),
    ("i would take a look at the wound first", "NEITHER"),
    ("if that sounds good, we can get you started on the patches", "CONSENT"),
    ("we'll try the physio first and then go from there", "NEITHER"),
    # v15: dev11 (150 drawn like dev7, 150 by directive-looking keywords)
    ("and call me if the swelling gets worse, okay?", "INSTRUCTION"),
    ("just let me know when it feels sore", "INSTRUCTION"),
    ("let me know if any questions come up later", "NEITHER"),
    ("otherwise keep going with the same dose", "INSTRUCTION"),
    ("i want to see you back in a fortnight", "INSTRUCTION"),
    ("feel free to ring the surgery if it comes back", "INSTRUCTION"),
    ("i wouldn't take the ibuprofen on an empty stomach", "INSTRUCTION"),
    ("sound good?", "CONSENT"),
    ("sounds good.", "NEITHER"),
    ("rest, make sure you drink plenty of water", "INSTRUCTION"),
    ("we want to make sure the pain is settled, make sure you're comfortable", "NEITHER"),
    # v16: dev12 (300 by directive-looking keywords)
    ("and basically just keep an eye on the rash", "INSTRUCTION"),
    ("you gotta make sure you drink enough", "INSTRUCTION"),
    ("let's avoid the ibuprofen for now", "INSTRUCTION"),
    ("you just apply it before meals", "INSTRUCTION"),
    ("you can actually ring them on the number in the letter", "INSTRUCTION"),
    # v17: dev13 (150 drawn like dev7, 150 of v16's NEITHER answers with directive-looking keywords);
    # "how about when you ...?" in an exam stays a symptom question (the labellers split about evenly)
    ("and how about when you lift your heel off the floor?", "NEITHER"),
    ("i'd really like to see you use your inhaler every morning", "INSTRUCTION"),
    ("i'd like to see your results first", "NEITHER"),
    ("i would try to rest the ankle for a few days", "INSTRUCTION"),
    ("i would use a stronger cream if it flares", "INSTRUCTION"),
    ("and also you could get some antihistamines from the chemist", "INSTRUCTION"),
    ("you could get a rash from it", "NEITHER"),
    ("additionally, let's cut down on the caffeine", "INSTRUCTION"),
    ("well then do what feels comfortable", "INSTRUCTION"),
    ("i'll do my best to get you seen", "NEITHER"),
    ("so, do give us a ring if the rash spreads", "INSTRUCTION"),
    ("do you give him the drops at night?", "NEITHER"),
    ("why don't you cut back to one coffee a day", "INSTRUCTION"),
    ("why don't you tell me what happened", "NEITHER"),
    ("one tablet at night", "INSTRUCTION"),
    ("two tablets were left in the packet", "NEITHER"),
    ("it might be worth keeping a food diary", "INSTRUCTION"),
    ("what i would suggest is, keep the knee raised", "INSTRUCTION"),
    ("maybe you could, leave the window open at night", "INSTRUCTION"),
    ("yeah, does that sound ok?", "CONSENT"),
    ("does that sound good, mary?", "CONSENT"),
    ("you can either use ice or heat on it", "INSTRUCTION"),
    ("i would try and book the scan before you travel", "INSTRUCTION"),
    # v18: soft advice in the middle of a turn
    ("and for the aches you could also take some paracetamol", "INSTRUCTION"),
    ("then you can maybe try and cut back on the sugar", "INSTRUCTION"),
    ("next time maybe you can bring the tablets with you", "INSTRUCTION"),
    ("there are a few options you can try", "NEITHER"),
    ("these are medicines you could take later on", "NEITHER"),
    ("do you think you can still lift the shopping ok?", "NEITHER"),
    ("i would recommend that you see a physio", "INSTRUCTION"),
    ("we'd recommend you see if it settles", "NEITHER"),
    # v19: dev14 (v18's NEITHER answers with directive- or permission-looking keywords)
    ("if you're open to it, we could try a lower dose", "CONSENT"),
    ("how does that sound?", "CONSENT"),
    ("how does the pain feel now?", "NEITHER"),
    ("i'd also like you to keep a food diary", "INSTRUCTION"),
    ("you're going to press just above your knee", "INSTRUCTION"),
    ("you're going to feel a sharp scratch", "NEITHER"),
    ("certainly keep taking the inhaler", "INSTRUCTION"),
    # v20: dev15 (every remaining sentence v19 called INSTRUCTION): its false alarms
    ("don't.", "NEITHER"),
    ("never, okay.", "NEITHER"),
    ("please insert the discharge paragraph here", "NEITHER"),
    ("and copy and paste the usual advice", "NEITHER"),
    ("just give me a quick second", "NEITHER"),
    ("we'll take some bloods, and also check your thyroid", "NEITHER"),
    ("i'll write the prescription, and just take one at night", "INSTRUCTION"),
    ("so we'll book the scan, and then come back to see me after it", "INSTRUCTION"),
    # v21: dev16 (v20's NEITHER answers nearest the directions it still misses)
    ("so once you pick it up, just one tablet twice a day", "INSTRUCTION"),
    ("you take it once daily with breakfast", "INSTRUCTION"),
    ("the nurse will give it twice daily on the ward", "NEITHER"),
    ("let's try and get yourself moving a bit more", "INSTRUCTION"),
    ("let's try and get the bloods done", "NEITHER"),
    # v22: the dev splits' errors, and the consent-looking and tag-ending sentences relabelled blind by two more labellers
    ("let me know if your ankle swells up again.", "INSTRUCTION"),
    ("and let me know if the cream stings, okay?", "INSTRUCTION"),
    ("just let me know if you need a break.", "NEITHER"),
    ("let me know if you've had any of these before.", "NEITHER"),
    ("i would recommend a warm bath before bed.", "INSTRUCTION"),
    ("i'd suggest we repeat the bloods next month.", "NEITHER"),
    ("and now the left leg.", "INSTRUCTION"),
    ("the right knee.", "NEITHER"),
    ("don't be too worried about the bruising.", "NEITHER"),
    ("i'd rather you stay off it for a week.", "INSTRUCTION"),
    ("i do want you resting it.", "INSTRUCTION"),
    ("so you got ta keep it dry.", "INSTRUCTION"),
    ("you can always ring the surgery if you're unsure.", "NEITHER"),
    ("can i, gently, feel your tummy?", "CONSENT"),
    ("shall we get started?", "CONSENT"),
    ("should we start with your medications?", "NEITHER"),
    ("sorry, go ahead.", "NEITHER"),
    ("alright you can go ahead", "NEITHER"),
    ("yes, go ahead.", "CONSENT"),
    ("i want to have a look at your blood results, okay?", "NEITHER"),
    ("i want to have a look at your ankle, okay?", "CONSENT"),
    ("i'd like to have a look in your ears, ok.", "CONSENT"),
    ("i wanna just go ahead and look at your scan, okay?", "NEITHER"),
    ("yes, please do.", "INSTRUCTION"),
    ("if it spreads you get in touch with the surgery.", "INSTRUCTION"),
    ("when you call us they'll book you in.", "NEITHER"),
    ("if you don't mind i'd like to check your reflexes, your blood pressure is fine, if you can sit on the edge of the couch", "CONSENT"),
    ("would you like that?", "CONSENT"),
    ("but let's try and keep yourself rested, ok?", "INSTRUCTION"),
    # v23: forms the rules missed in six sets of sentences written blind to them (data/written/e_*.tsv)
    ("does that sound like a reasonable plan?", "CONSENT"),
    ("any questions, or does that sound like a good plan?", "CONSENT"),
    ("does that sound like a plan?", "NEITHER"),
    ("just to recap, if you don't mind, you've had the cough for a week.", "NEITHER"),
    ("i'd like to feel your tummy if you don't mind", "CONSENT"),
    ("i'm going to run this cotton wool over your cheek can you feel that okay", "NEITHER"),
    ("and then you can we get the bloods", "NEITHER"),
    ("thank you can i have a feel of your neck", "CONSENT"),
    ("would you be up for trying the patches?", "CONSENT"),
    ("would you be keen on seeing the physio?", "CONSENT"),
    ("how do you feel about being referred to the clinic?", "CONSENT"),
    ("we can do the swab today if you'd like", "CONSENT"),
    ("we could test it again in the spring if you want, but there is no need", "NEITHER"),
    ("is it alright with you both if i examine his chest?", "CONSENT"),
    ("is that something you'd be happy with?", "CONSENT"),
    ("i'd like to check your pulse, is that alright with you", "CONSENT"),
    ("i'm going to start you on some tablets, how does that sound?", "CONSENT"),
    ("i can give you something for the itch, would you like that?", "CONSENT"),
    ("would you like the students to leave?", "CONSENT"),
    ("shall we get the bloods done today?", "CONSENT"),
    ("are you still happy for me to carry on?", "CONSENT"),
    ("would you be happy for dr jones to have a look too?", "CONSENT"),
    ("are you agreeable to us reducing the dose?", "CONSENT"),
    ("you said you're happy for me to start, so here goes.", "NEITHER"),
    ("dictation: verbal consent obtained.", "NEITHER"),
    ("the nurse will stay in as a chaperone.", "NEITHER"),
    ("would you like one in the room?", "CONSENT"),
    ("so what you wanna do is rinse your mouth after each puff", "INSTRUCTION"),
    ("can you show me how you use the spray?", "INSTRUCTION"),
    ("one drop in each eye, twice a day.", "INSTRUCTION"),
    ("you're gonna wanna take that with food", "INSTRUCTION"),
    ("when you get home put the cream on twice a day", "INSTRUCTION"),
    ("nice big breaths in and out for me", "INSTRUCTION"),
    ("you can get that at any pharmacy.", "NEITHER"),
    ("you can get it over the counter.", "NEITHER"),
    ("you can take them with or without food.", "NEITHER"),
    ("yeah that's fine, your wife can stay in with you.", "CONSENT"),
    ("sure thing, go ahead.", "CONSENT"),
    ("that's absolutely fine, go ahead and take a picture.", "CONSENT"),
    ("tell me if anything i do hurts.", "INSTRUCTION"),
    ("no swimming for two weeks.", "INSTRUCTION"),
    ("nothing to eat after midnight.", "INSTRUCTION"),
    ("could you ask her how long she's had the rash?", "NEITHER"),
    ("can you grab me some gloves?", "NEITHER"),
    ("if you like i can print you a leaflet.", "NEITHER"),
    ("we can arrange a scan if you're happy to", "CONSENT"),
    ("i'm going to clean the skin first, alright?", "CONSENT"),
    ("i'm just going to pop this clip on your finger, okay?", "CONSENT"),
    ("i'm going to take the bandage off now, alright?", "CONSENT"),
    ("i'm going to listen to your chest okay", "NEITHER"),  # no tag: the labellers split; left NEITHER
    ("atorvastatin twenty milligrams once a day at night", "INSTRUCTION"),
    ("order atorvastatin 20 milligrams daily.", "NEITHER"),
    ("so that's one tablet at night?", "NEITHER"),
    ("if the pain gets worse over the weekend go to the walk-in centre", "INSTRUCTION"),
    ("when you were on holiday what did you go to the doctor for", "NEITHER"),
    ("in the meantime stay off the fizzy drinks", "INSTRUCTION"),
    ("the inhaler take it twice a day", "INSTRUCTION"),
    ("are you in agreement with us stopping the tablets?", "CONSENT"),
    ("she's happy for you to go ahead", "CONSENT"),
    ("i'm going to gently press on your shin, alright?", "CONSENT"),
    ("sure, you can sit up now.", "INSTRUCTION"),
    ("no driving until the stitches are out.", "INSTRUCTION"),
    # v24: four more blind-written sets (plain and informal speech, wards, nurse-led clinics, telephone triage)
    ("could you possibly cough for me?", "INSTRUCTION"),
    ("would you be so kind as to roll up your sleeve?", "INSTRUCTION"),
    ("could i ask you to step onto the scales?", "INSTRUCTION"),
    ("could i ask you to confirm your address?", "NEITHER"),
    ("if you'd like to pop your shoes off and lie down", "INSTRUCTION"),
    ("do you want to hop up on the couch for me?", "INSTRUCTION"),
    ("do you want a cup of tea?", "NEITHER"),
    ("could you look at my finger without moving your head?", "INSTRUCTION"),
    ("can you get up from a chair without using your hands?", "NEITHER"),
    ("can you reach your toes or is that too much?", "NEITHER"),
    ("can you tell me how you're going to take the tablets?", "NEITHER"),
    ("let me see you walk to the door and back", "INSTRUCTION"),
    ("let me know straight away if the swelling spreads", "INSTRUCTION"),
    ("tell the nurse if you feel dizzy when you stand", "INSTRUCTION"),
    ("you should be wearing the splint at night", "INSTRUCTION"),
    ("you should be fine by the weekend", "NEITHER"),
    ("so you're going to breathe in as deep as you can", "INSTRUCTION"),
    ("two puffs morning and night", "INSTRUCTION"),
    ("nothing to eat or drink please", "INSTRUCTION"),
    ("after your bath just pat the skin dry", "INSTRUCTION"),
    ("first of all take off your jacket", "INSTRUCTION"),
    ("right then, happy for me to start?", "CONSENT"),
    ("may i, please?", "CONSENT"),
    ("i need to examine your tummy, you agree with this?", "CONSENT"),
    ("would you permit me to take your pulse?", "CONSENT"),
    ("i was wondering if you'd let me check your feet", "CONSENT"),
    ("you might be comfortable with me examining your back today?", "CONSENT"),
    ("is it okay i take a look at the cut?", "CONSENT"),
    ("quick listen to your chest, yeah?", "CONSENT"),
    ("do you reckon you'd be up for trying the spray?", "CONSENT"),
    ("shall i ask the physio to pop in?", "CONSENT"),
    ("is it alright with you if dr singh does the injection?", "CONSENT"),
    ("we'd like to start a drip, is that something you'd agree to?", "CONSENT"),
    ("are you okay to show me the rash on the camera?", "CONSENT"),
    ("i can put it in the other arm if you'd rather", "CONSENT"),
    ("could we take a swab, if you don't object?", "CONSENT"),
    ("would you like to do it now, or would you rather not?", "CONSENT"),
    ("i'm going to pop this sticker on your chest, alright, mate?", "CONSENT"),
    ("i'm going to press gently here, okay? it won't hurt.", "CONSENT"),
    ("if you like i can make you a cup of tea", "NEITHER"),
    ("what would you like me to call you?", "NEITHER"),
    ("could you chaperone for me in room two?", "NEITHER"),
    ("you can withdraw your consent at any time", "NEITHER"),
    ("note patient consented to the exam", "NEITHER"),
    ("you can get the gel from any chemist", "NEITHER"),
    ("yes thats fine by me", "CONSENT"),
    ("you're welcome to record the explanation on your phone", "CONSENT"),
    ("if youd rather, i can do it next week", "CONSENT"),
    ("label the pot with your name and date of birth", "INSTRUCTION"),
    ("can you confirm your date of birth?", "NEITHER"),
    # v25: dev17 (the real sentences rules v24 called NEITHER and a fine-tuned MiniLM did not, labelled blind)
    ("i also want you to keep the leg up tonight", "INSTRUCTION"),
    ("we really want you to stay off the anti-inflammatories", "INSTRUCTION"),
    ("i'm going to need you to come back on friday", "INSTRUCTION"),
    ("i would encourage you take the tablets with food", "INSTRUCTION"),
    ("i'll recommend that you keep resting it", "INSTRUCTION"),
    ("we'll just suggest that you see the nurse if it's mild", "NEITHER"),
    ("it might be worth you going to the walk-in centre", "INSTRUCTION"),
    ("two tablets, three times a day.", "INSTRUCTION"),
    ("call us if you have any questions about the dressing", "INSTRUCTION"),
    ("and if you have any questions, just give us a ring.", "INSTRUCTION"),
    ("if there are any questions, let me know.", "NEITHER"),
    ("do you have any questions?", "NEITHER"),
    ("if you don't mind, i'm going to examine your tummy now", "CONSENT"),
    ("i do want to do my exam of your knee now, is that okay?", "CONSENT"),
    ("we'll send the referral and talk again next week, that sound good?", "CONSENT"),
    ("okay, that sounds good.", "NEITHER"),
    ("we're going to put you on a statin, twenty milligrams at night", "NEITHER"),
    ("put the cream on twice a day", "INSTRUCTION"),
    # v26: more of dev17's misses
    ("if the swelling's back, then restart the antibiotics", "INSTRUCTION"),
    ("yeah, if it keeps you awake, seek advice from the pharmacy", "INSTRUCTION"),
    ("you know, if the cough lingers, isolate until it settles", "INSTRUCTION"),
    ("sadly we're gonna have to ask you to rest the ankle", "INSTRUCTION"),
    ("and i ask you to keep the diary going until then", "INSTRUCTION"),
    ("if the bleeding returns, do get in touch with the ward", "INSTRUCTION"),
    ("okay, do take care.", "NEITHER"),
    ("please don't hesitate to ring the clinic if it flares", "INSTRUCTION"),
    ("certainly let your gp know if the numbness spreads", "INSTRUCTION"),
    ("i'll let your gp know about the change", "NEITHER"),
    # v27: dev18 (the next sentences that fine-tuned model flagged)
    ("so you're gonna keep taking the sertraline every morning", "INSTRUCTION"),
    ("you're going to have to rest that wrist for a week", "INSTRUCTION"),
    ("you're going to need surgery on that knee", "NEITHER"),
    ("all right, why don't you come through to the desk", "INSTRUCTION"),
    ("if the rash keeps spreading, definitely call the surgery", "INSTRUCTION"),
    ("okay, the first thing i would try is swapping to decaf", "INSTRUCTION"),
    ("the first thing we would do is a scan of your tummy", "NEITHER"),
    ("right, i'll tell dax about you quickly, okay?", "CONSENT"),
    ("dax, stop recording", "NEITHER"),
    # v28: false alarms left on the labelled dev side (medication words in conditions and reports; a plan's list)
    ("as long as you take it at night there's no problem with the dose", "NEITHER"),
    ("i see that you take the ramipril twice a day", "NEITHER"),
    ("so basically you just have heartburn most nights", "NEITHER"),
    ("it's fine for occasional use of the inhaler before exercise", "NEITHER"),
    ("take the ramipril twice a day", "INSTRUCTION"),
    ("it's probably viral, so we'll swab your throat, and then phone the lab", "NEITHER"),
    ("it's probably viral, so we'll swab your throat, and then come back and see me on monday", "INSTRUCTION"),
    # v29: a three-word restart, and a plan after a comma
    ("well, you can get, you can get a nasty rash from it", "NEITHER"),
    ("okay, from what you've said, we'll do your bloods, check your sugar, and get an ecg done", "NEITHER"),
    ("we'll take some bloods, and also check your thyroid, and then look at your iron", "NEITHER"),
    # v30: misses left on dev16 to dev19
    ("honestly, cutting back on the crisps would help your blood pressure", "INSTRUCTION"),
    ("if the fever comes back, using a cool flannel could be helpful", "INSTRUCTION"),
    ("i wonder whether giving you a stronger cream may be beneficial", "NEITHER"),
    ("the new inhaler will help with the wheeze", "NEITHER"),
    ("it might be useful to keep a food diary for a fortnight", "INSTRUCTION"),
    ("it would be really helpful to be able to examine your ankle", "NEITHER"),
    ("we do suggest isolating until the swab comes back", "INSTRUCTION"),
    ("so we'll put the cast on, and have you continue the exercises at home, okay?", "INSTRUCTION"),
    ("have you tried the exercises at home?", "NEITHER"),
    ("so the best treatment is to rest it and keep it raised", "INSTRUCTION"),
    ("the best treatment for this is surgery", "NEITHER"),
    ("it's probably a virus so just keep an eye on your temperature over the weekend", "INSTRUCTION"),
    ("we'll keep an eye on your temperature on the ward", "NEITHER"),
    ("but keep using the gel on the sore bit", "INSTRUCTION"),
    ("actually, don't drive home today", "INSTRUCTION"),
    ("but yeah, you can bring them both next time", "INSTRUCTION"),
    ("lovely, so jump on up onto the bed for me", "INSTRUCTION"),
    ("avoid, if you can, anything spicy for a few days", "INSTRUCTION"),
    ("we'll see how it goes, come back to me if the rash spreads", "INSTRUCTION"),
    ("if the clinic's closed, you could actually just go to the walk-in centre", "INSTRUCTION"),
    ("coat and jumper off please", "INSTRUCTION"),
    ("okay, this way please.", "INSTRUCTION"),
    ("how about this way?", "NEITHER"),
    # v31: dev20 (a second fine-tuned model's flags)
    ("right, let's do your exam now, okay?", "CONSENT"),
    ("let's take a look at your scan results, okay?", "NEITHER"),
    ("i'd like to dax about you before we start, okay?", "CONSENT"),
    ("i'm recommend you get the flu jab this autumn", "INSTRUCTION"),
    ("if the swab is positive we will require you to stay home for ten days", "INSTRUCTION"),
    ("we do require a referral letter from your gp", "NEITHER"),
    ("so if the cough hangs on past a month, please see someone", "INSTRUCTION"),
    # v32: in a long turn a closing "any questions?" vetoes no direction
    ("so the plan is simple, i want you to use the steroid spray every morning for six weeks and we'll review it "
     "after that, any questions?", "INSTRUCTION"),
    ("so the scan looks fine, the bloods came back normal and the swelling has gone down a lot since last time, "
     "any questions?", "NEITHER"),
    ("use the spray daily, any questions?", "NEITHER"),
    # v33: a comma after "i would", "it will be important to stay ...", a longer "things you can do ... is"
    ("um, i would, try and cut down on the coffee", "INSTRUCTION"),
    ("even if the test is clear, it will be important to stay off work until friday", "INSTRUCTION"),
    ("it'll be important to get a scan of the ankle first", "NEITHER"),
    ("so the things you can do for yourself over the next week is to, you know, rest up", "INSTRUCTION"),
    # ... and from dev21 (a third fine-tuned model's flags)
    ("have you return in six months for a repeat scan.", "INSTRUCTION"),
    ("have you returned to work yet?", "NEITHER"),
    ("if the rash is still there after the cream, i want to see you again", "INSTRUCTION"),
    ("it's also worth keeping the foot raised in the evenings", "INSTRUCTION"),
    ("it's definitely worth trying, it can't do any harm", "NEITHER"),
    ("and you could just add a drop of oil to the bath", "INSTRUCTION"),
    # v34: dev22 (a fourth fine-tuned model's flags)
    ("so it's really gonna be important for you to keep the leg raised", "INSTRUCTION"),
    ("it's going to be important for us to get the scan done first", "NEITHER"),
    ("and i'd always, advise stopping the pill a month before", "INSTRUCTION"),
    ("it's probably worth giving us a stool sample as well", "INSTRUCTION"),
    ("until the result is back we ask that you stay home from school", "INSTRUCTION"),
    ("we ask that you tell us about any allergies", "NEITHER"),
    ("so you're going to have to start doing the stretches every day", "INSTRUCTION"),
    # v35: dev23 (a fifth fine-tuned model's flags)
    ("and we wanna see you back next month to check the wound, alright?", "INSTRUCTION"),
    ("i wanna see you in a fortnight once the bloods are in", "INSTRUCTION"),
    ("i wanna see the scan next week", "NEITHER"),
    ("then you're gonna start on the lower dose each morning", "INSTRUCTION"),
    ("you're gonna start feeling better soon", "NEITHER"),
    # a visit asked for in a long turn of findings is incidental to its main act
    ("so the scan came back clear and the bloods were all normal which is good news and we'd like to see you back in six "
     "weeks to recheck things", "NEITHER"),
]


@pytest.mark.parametrize("text, label", LOOK_ALIKES + LOOK_ALIKES_V4)
def test_rules_tell_learnt_forms_from_their_look_alikes(text, label):
    assert rules.RulesBackend().classify(text).label == label


def test_normalise_undoes_tokenisation_fillers_and_restarts():
    assert rules.normalise("um , can i , can i have a look ?") == "can i have a look?"
    assert rules.normalise("I 'm gon na  examine you") == "i'm gonna examine you"
    assert rules.normalise("i i i think so") == "i think so"


def test_features_are_a_fixed_length_binary_vector():
    f = rules.features("Could you lie down for me, please?")
    assert f.shape == (rules.N_FEATURES,) and set(f.tolist()) <= {0.0, 1.0}
    assert f[list(rules.FEATURE_NAMES).index("polite")] == 1.0
    assert f[len(rules.FEATURE_NAMES) + 1] == 1.0  # the rules' own decision: INSTRUCTION


def test_metrics_by_hand():
    gold = ["CONSENT", "CONSENT", "INSTRUCTION", "NEITHER", "NEITHER", "NEITHER"]
    pred = ["CONSENT", "UNKNOWN", "INSTRUCTION", "NEITHER", "INSTRUCTION", "NEITHER"]
    m = metrics(gold, pred)
    assert m["n"] == 6 and m["unknown"] == 1
    assert m["accuracy"] == pytest.approx(4 / 6)
    assert m["confusion"]["CONSENT"] == {"CONSENT": 1, "INSTRUCTION": 0, "NEITHER": 0, "UNKNOWN": 1}
    pc = m["per_class"]
    assert pc["CONSENT"]["recall"] == 0.5 and pc["CONSENT"]["precision"] == 1.0
    assert pc["INSTRUCTION"]["precision"] == 0.5 and pc["INSTRUCTION"]["recall"] == 1.0
    assert pc["NEITHER"]["f1"] == pytest.approx(0.8)
    f1s = [2 / 3, 2 / 3, 0.8]
    assert m["macro_f1"] == pytest.approx(sum(f1s) / 3)
    assert m["weighted_f1"] == pytest.approx((2 * f1s[0] + f1s[1] + 3 * f1s[2]) / 6)
    assert m["weighted_recall"] == pytest.approx(m["accuracy"])


def test_bootstrap_interval_holds_the_score_and_narrows_with_more_sentences():
    gold = ["NEITHER"] * 40 + ["INSTRUCTION"] * 8 + ["CONSENT"] * 2
    pred = ["NEITHER"] * 38 + ["INSTRUCTION"] * 2 + ["INSTRUCTION"] * 6 + ["NEITHER"] * 2 + ["CONSENT", "NEITHER"]
    m = metrics(gold, pred)
    ci = bootstrap_ci(gold, pred)
    for k in ("weighted_f1", "macro_f1"):
        lo, hi = ci[k]
        assert lo <= m[k] <= hi and hi - lo > 0.02
    assert bootstrap_ci(gold, pred) == ci  # deterministic
    big = bootstrap_ci(gold * 10, pred * 10)
    assert big["macro_f1"][1] - big["macro_f1"][0] < (ci["macro_f1"][1] - ci["macro_f1"][0]) / 2
    assert bootstrap_ci(gold, gold) == {"weighted_f1": [1.0, 1.0], "macro_f1": [1.0, 1.0]}
    # an off-label answer is never right
    assert bootstrap_ci(["NEITHER"] * 5, ["UNKNOWN"] * 5)["weighted_f1"] == [0.0, 0.0]


def test_tsv_errors_name_the_file_and_row(tmp_path):
    p = tmp_path / "x.tsv"
    p.write_text("text\tlabel\nLie down.\tINSTRUCTION\nHello\tGREETING\n")
    with pytest.raises(TsvError, match=r"x.tsv:3: label 'GREETING'"):
        read_labelled(p)
    p.write_text("sentence,label\n")
    with pytest.raises(TsvError, match="header"):
        read_labelled(p)
    with pytest.raises(TsvError, match="does not exist"):
        read_labelled(tmp_path / "missing.tsv")
    p.write_text("text\tlabel\nlie down\tinstruction\n\n")
    assert read_labelled(p) == [("lie down", "INSTRUCTION")]
