"""Our own vocabulary for the synthetic training set (written for medgest, not taken
from any transcript): actions a clinician asks of a patient, things a clinician asks
permission for, and the look-alikes that are neither."""
from __future__ import annotations

# -- things a patient can be told to do (imperative verb phrases) ---------------
EXAM_ACTIONS = [
    "take a deep breath in", "take a big breath in and hold it", "breathe out slowly", "breathe in through your nose",
    "breathe out through your mouth", "breathe normally", "take some nice deep breaths", "hold your breath",
    "breathe in and out quite deeply", "lie back on the bed", "lie flat on your back", "lie down on the couch",
    "sit up straight", "sit forward a little", "sit on the side of the bed", "stand up", "stand with your feet together",
    "stand up nice and tall", "raise your right arm", "lift your left arm above your head", "raise both arms out to the side",
    "lift your leg off the bed", "lift your right leg up straight", "push against my hand", "push your foot down against my hand",
    "pull me towards you", "pull your knee up to your chest", "squeeze my fingers", "squeeze my hands as tight as you can",
    "grip my hand", "follow my finger with just your eyes", "keep your head still and follow the light", "look straight ahead",
    "look up at the ceiling", "fix your gaze on my nose", "look to the left", "point to where it hurts", "point to the sore spot",
    "show me where the pain is", "open your mouth wide", "say ahh", "stick your tongue out", "close your eyes",
    "shut your eyes tight", "bend your knee", "bend your elbow", "straighten your leg", "straighten your arm out",
    "turn your head towards the window", "look over your right shoulder", "roll onto your side", "roll onto your left side",
    "turn over onto your front", "relax your arm", "let your arm go floppy", "relax your tummy muscles", "cough for me",
    "give me a big cough", "swallow for me", "take a sip of water and swallow", "keep your arms out in front of you",
    "hold your arms out with your palms up", "walk to the door and back", "walk across the room for me",
    "touch your nose with your finger", "touch my finger and then your nose", "show me your hands", "make a fist",
    "spread your fingers wide", "wiggle your toes", "curl your toes", "tilt your head back", "tilt your chin up",
    "put your chin on your chest", "blow into this tube as hard as you can", "press down with your foot",
    "shrug your shoulders", "smile for me", "puff out your cheeks", "raise your eyebrows", "pop up onto the couch",
    "hop up onto the bed", "slip your shoes off", "take your shoes and socks off", "roll up your sleeve",
    "lean forward for me", "cross your arms over your chest", "stand on your tiptoes", "walk on your heels",
    "touch your toes", "lift your top up", "undo the top couple of buttons", "keep still", "stay nice and still",
    "bring your knee up to your chest", "kick your leg out straight", "rest your arm on the table",
    "pinch my finger", "pull your toes towards you", "point your toes down", "turn your palms up to the ceiling",
    "rotate your arm outwards", "bend forward and try to touch the floor", "lean back as far as is comfortable",
    "turn your body to the side", "put your hands on your hips", "put your hand behind your back",
    "put your hands together like you're praying", "hold your arms up like you're carrying a tray",
    "keep your eyes on me", "clench your teeth", "bite down", "lie on your tummy", "relax and let me take the weight",
    "lift your head off the pillow", "tuck your chin in", "hold that position", "hold it there",
    "stand on one leg", "squat down and stand back up", "step up onto the scales", "lift your arms up to the ceiling",
    "tap your foot", "move your fingers", "stretch your arms out", "put your arm out straight",
    "say ninety nine", "count backwards from twenty", "read the top line of the chart", "cover your left eye",
    "reach forward as far as you can", "resist me", "don't let me push your arm down", "keep your eyes closed",
]
TREATMENT_ACTIONS = [
    "take one tablet twice a day", "take two tablets every four to six hours", "take it with food",
    "take the antibiotics until the course is finished", "take one capsule at night", "take the tablets in the morning",
    "use the inhaler two puffs when you're wheezy", "use the blue inhaler before exercise", "use the spray once a day",
    "apply the cream thinly twice a day", "apply the ointment to the patch at night", "put two drops in each eye at night",
    "put the patch on your upper arm", "drink plenty of fluids", "drink lots of water", "keep the dressing dry",
    "rest the ankle and keep it raised", "keep your leg up when you're sitting", "put some ice on it for twenty minutes",
    "come back if it gets any worse", "come back to see me in a fortnight", "book an appointment with the nurse",
    "book in for a blood test next week", "call an ambulance if the chest pain comes back", "ring us if you get a fever",
    "stop taking the ibuprofen", "stop the tablets if you get a rash", "avoid heavy lifting for six weeks",
    "avoid alcohol while you're on these", "try to cut down on your drinking", "cut down on salt",
    "keep a diary of your headaches", "check your blood sugar before meals", "measure your blood pressure every morning",
    "wear the splint at night", "sleep with an extra pillow", "gargle with salt water", "finish the whole course",
    "carry on with your usual tablets", "keep taking the iron tablets", "start the new tablets tomorrow morning",
    "increase the dose to two puffs", "reduce the steroid by one tablet a week", "chew the tablet before swallowing",
    "get plenty of rest", "go to the emergency department if the bleeding doesn't stop", "wash the area gently with warm water",
    "do these stretches three times a day", "walk for half an hour every day", "eat little and often",
    "bring your inhaler with you next time", "bring a urine sample in the morning", "have nothing to eat after midnight",
]
# -- things a clinician asks permission for (first person verb phrases) ----------
PROCEDURES = [
    "examine your chest", "have a listen to your chest", "listen to your heart", "listen to your lungs", "feel your tummy",
    "press on your tummy", "have a feel of your abdomen", "take a look at your throat", "look in your ears",
    "look in your mouth", "check your blood pressure", "take your blood pressure", "take a blood sample",
    "take some blood", "examine your knee", "check the knee over", "feel the glands in your neck",
    "examine your back", "examine your feet", "check your pulse", "take your temperature", "check your reflexes",
    "test your reflexes with this hammer", "look at your eyes with a light", "shine a light in your eyes",
    "have a look at that rash", "check the wound dressing", "examine the lump", "do an internal examination",
    "do a rectal examination", "examine you with a chaperone present", "touch your shoulder", "move your arm around a bit",
    "bend your knee for you", "lift your leg for you", "give you an injection", "give you the vaccine today",
    "put a cannula in your arm", "take a swab from your throat", "do a swab", "put this clip on your finger",
    "put the cuff on your arm", "use the ultrasound on your tummy", "check your sugar level with a finger prick",
    "take a photo of the rash for your notes", "record this consultation", "have a medical student sit in",
    "refer you to the specialist", "refer you to the physio", "send you for an x ray", "share your results with your gp",
    "speak to your wife about this", "talk to your daughter about your care", "call your next of kin",
    "write to your employer", "send a letter to the hospital", "pass your details to the district nurse",
    "lift up your top so i can see your tummy", "undo your gown at the back", "roll up your trouser leg",
    "weigh you", "measure your height", "feel your pulses in your feet", "examine your eyes", "check your ears",
    "press around your ankle", "feel your wrist", "have a look at your skin", "look at your tongue",
    "take a urine sample", "run a quick heart tracing", "put some stickers on your chest for an ecg",
    "start you on some antibiotics", "book you in for the operation", "go ahead with the injection",
]
CONSENT_NOUNS = [
    "the examination", "the injection", "the blood test", "the procedure", "the vaccine", "a chest examination",
    "an internal examination", "the operation", "the scan", "the swab", "the ecg", "the treatment", "the biopsy",
    "a student being present", "the referral", "me examining you", "the physical exam",
]
# -- look-alikes ---------------------------------------------------------------
SYMPTOM_ACTIONS = [
    "lift your arm", "bend your knee", "walk up the stairs", "climb stairs", "take a deep breath", "breathe in",
    "cough", "swallow", "lie flat", "lie down at night", "stand up quickly", "turn your head", "bend forward",
    "move your neck", "raise your arm above your head", "walk", "run", "eat", "open your mouth", "look at bright lights",
    "sit for a long time", "kneel", "grip things", "go to the toilet", "pass urine", "bend down", "get out of a chair",
    "press on it", "touch it", "lie on that side", "exercise", "first get up", "turn over in bed",
]
SYMPTOM_Q = [
    "does it hurt when you {s}?", "is the pain worse when you {s}?", "does your breathing get bad when you {s}?",
    "does anything happen when you {s}?", "have you noticed pain when you {s}?", "is it painful to {s}?",
    "do you find it hard to {s}?", "have you been able to {s}?", "are you able to {s} at home?",
    "can you {s} without any pain?", "does it get better when you {s}?", "does the pain come on when you {s}?",
    "do you feel dizzy when you {s}?", "when you {s}, does it hurt?", "what happens when you {s}?",
    "is it stiff when you {s}?", "does it click when you {s}?", "did it start when you tried to {s}?",
    "any trouble when you {s}?", "is it easier to {s} in the afternoon?",
]
HISTORY_Q = [
    "how long have you had the pain?", "when did it start?", "have you had any fever?", "do you smoke?",
    "how much alcohol do you drink in a week?", "any allergies to medication?", "does anything make it better?",
    "what were you doing when it started?", "have you had anything like this before?", "where exactly is the pain?",
    "how would you put the pain into words?", "is it a sharp pain or more of a dull ache?", "does it go anywhere else?",
    "out of ten, how bad would you say it is?", "are you on any regular medications?", "does heart disease run in the family?",
    "have you lost any weight recently?", "how's your appetite been?", "how are you sleeping?", "have you had any chest pain?",
    "any blood when you open your bowels?", "any nausea or vomiting?", "have you been coughing anything up?",
    "what colour is the phlegm?", "who's at home with you?", "what do you do for work?", "how's your mood been?",
    "have you tried anything for it?", "did the paracetamol help at all?", "is it constant, or on and off?",
    "what made you come in today?", "what brings you in today?", "how can i help you today?", "how have you been?",
    "is there anything else bothering you?", "have you had your periods as normal?", "any problems with your waterworks?",
    "has anyone else at home been unwell?", "have you travelled anywhere recently?", "do you get any headaches?",
    "tell me a bit more about the pain", "tell me about your breathing", "talk me through what happened",
    "could you say a little more on that?", "can you tell me when it started?", "could you describe it for me?",
]
INFO_REQ = [
    "can i get your full name please?", "could i take your date of birth?", "can you confirm your address for me?",
    "could you tell me your date of birth?", "can i just check your name and date of birth?", "what's your phone number?",
    "can i have your first line of address?", "and what's your postcode?", "could i get a contact number for you?",
    "can you spell your surname for me?", "who is your next of kin?", "can i ask how old you are?",
    "may i ask what you do for a living?", "can i ask a few questions about your health?", "could i ask about your family?",
    "can i just confirm which pharmacy you use?", "could you give me your nhs number?", "can i ask if you drink alcohol?",
]
PLANS = [
    "i'm going to listen to your chest now", "i'll just have a feel of your tummy", "i'm going to prescribe some antibiotics",
    "we'll get some bloods done", "let me have a quick look", "i'm going to press on your tummy now",
    "i'm going to refer you to the hospital", "i'll send a letter to your gp", "we're going to do an x ray",
    "i'm just going to check your blood pressure", "next i'm going to look in your ears", "i'll examine your knee now",
    "i'll do you a prescription", "we'll start you on a low dose", "i'm going to book you a follow up",
    "let me just wash my hands", "let me have a look at the rash", "i'll arrange a scan for you",
    "so i'm going to feel the glands in your neck", "i'm now going to test your reflexes", "i'll pop the cuff on your arm",
    "i'm going to ask you some questions about your bowels", "let me just check your notes", "i'll be gentle",
    "i'm going to shine a light in your eyes", "we're going to keep you in overnight", "i'm going to give you a leaflet",
    "i'll call you with the results", "i'm going to move your arm around", "i'm going to tap on your back",
]
DEVICE_CMDS = [
    "computer, open the last scan", "alexa, set a timer for five minutes", "dax, start recording", "computer, next page",
    "hey dax, add that to the note", "siri, call reception", "system, print the prescription", "dragon, stop dictation",
    "computer, show me the chest x ray", "alexa, turn the lights down", "dax, finalise the note", "printer, print two copies",
    "nurse, could you pass me the gloves?", "can someone get the door please?", "sister, can you bring the ecg machine?",
    "could someone grab me a gown?", "nurse, can you take these bloods to the lab?", "computer, zoom in on that",
]
# not a bare "does that sound okay?": said after a proposal it asks agreement (CONSENT, rules v12)
UNDERSTAND = [
    "does that make sense?", "is that okay?", "okay?", "do you have any questions?", "does that all make sense?",
    "is that clear?", "do you understand?", "are you with me so far?", "any questions about that?", "is that all clear?",
    "have you got any questions for me?", "is there anything you'd like to ask?", "are you following?", "all right?",
    "is that alright?", "does that answer your question?", "is there anything i haven't covered?",
]
EXPLAIN = [
    "it sounds like you have a chest infection", "your blood pressure is a little bit high", "the tablets can make you drowsy",
    "smoking is bad for your lungs", "exercise is really good for your heart", "that's very common at your age",
    "the scan looked completely normal", "i think this is most likely a virus", "it should settle in a week or two",
    "your bloods came back fine", "this is what we call tennis elbow", "the antibiotics take a couple of days to work",
    "it's nothing to worry about", "some people find it helps to lie down", "the nurse will ask you to breathe into a tube",
    "during the scan you'll be asked to lie very still", "when you breathe in, your lungs fill with air",
    "the physio will show you some exercises", "a lot of people take paracetamol for this", "your heart sounds normal",
    "your chest sounds clear", "there's a bit of swelling around the joint", "that's a good sign",
    "the results will take about a week", "we see this quite a lot in the winter", "it might be your gallbladder",
    "the inhaler opens up your airways", "it's important that you keep taking them", "the pain should ease off gradually",
    "i can see some redness at the back of your throat", "this could be related to your diet",
    "the tablets lower your cholesterol", "most people get better without treatment", "diabetes can affect your eyes",
    "the swelling is probably from the sprain", "i'm not too concerned about it", "it's a really common problem",
    "the operation is usually done as a day case", "your sugar levels have been a bit high", "walking is great exercise",
]
SOCIAL = [
    "i'm sorry to hear that", "that must be really difficult", "i understand", "that sounds really tough",
    "hi, i'm doctor patel", "nice to meet you", "thanks for coming in", "good morning", "hello there", "take care",
    "see you next week", "lovely to see you again", "no problem at all", "you're welcome", "thank you for waiting",
    "how are you doing today?", "that's great to hear", "i can imagine that's worrying", "we'll get to the bottom of it",
    "don't worry, we'll sort it out", "it's good that you came in", "i hope you feel better soon", "bye now",
    "that's brilliant", "well done", "you're doing really well", "perfect, thank you", "great, that's really helpful",
    "right, okay", "okay", "mm hmm", "lovely", "sure", "yeah", "alright then", "okay so", "and um", "right",
    "i see", "okay great", "so yeah", "fair enough", "absolutely", "oh dear", "gosh", "that's fine", "no worries",
]

# -- second round: categories the guidelines name that the first set lacked ------
RECORDS = [
    "latest bloods", "chest x ray", "kidney function", "liver tests", "cholesterol results", "thyroid levels",
    "mri report", "ultrasound", "ecg from last week", "medication list", "discharge letter", "vitals", "hba1c",
    "potassium", "lipid panel", "urine results", "last clinic letter", "allergy list", "blood pressure readings",
    "full blood count", "ct report", "spirometry", "weight chart", "vaccination record", "referral letter",
]
ASSISTANT_CMDS = [
    "show me the {r}", "pull up the {r}", "open the {r}", "bring up her {r}", "show me his {r}", "pull up their {r}",
    "go to the {r}", "order the {r} again", "add the {r} to the note", "please note the {r} in the plan",
    "put the {r} under results", "open up the {r} from march", "show me the {r} please", "next, the {r}",
]
NAMES = ["john", "mary", "mr jones", "sarah", "mrs patel", "david", "emma", "ahmed", "linda", "george", "ms khan", "tom"]
FAREWELLS = ["take care {n}", "bye {n}", "thanks {n}, take care", "look after yourself {n}", "take care now",
             "see you soon {n}", "all the best {n}", "good to see you {n}", "nice to meet you {n}", "hi {n}, come in"]
CHECK_WRAPS = ["quick check, {q}", "can i just ask, {q}", "could i just check, {q}", "can i ask, {q}",
               "may i just clarify, {q}", "sorry, can i just ask, {q}", "and one check, {q}"]
CHECK_ALONE = ["can i just double check?", "can i just ask?", "could i just clarify something?", "can i ask one more thing?",
               "may i ask a quick question?", "can i just check something?", "can i just recap?", "can i summarise?",
               "could i just go back to something you said?", "can i just confirm that?"]
INFO_YOU_WRAPS = ["would it be okay if you could {i}?", "is it alright if you {i}?", "would you mind {ig}?",
                  "do you mind {ig}?", "if you could {i}, that would be great.", "is it okay if you {i} first?"]
INFO_ACTS = ["tell me your date of birth", "give me your postcode", "confirm your surname", "spell your first name",
             "tell me your address", "talk me through what's been going on", "begin by explaining why you've come",
             "describe the pain", "explain what you mean by dizzy", "tell me about your medications",
             "give me a contact number", "repeat that for me", "say that again", "tell me when it started"]
SENSATIONS = ["you'll feel a sharp scratch", "you might feel a bit of pressure now", "this might be a little cold",
              "you'll hear a click", "it might sting for a second", "this can feel a bit uncomfortable",
              "you may feel a bit of warmth", "there'll be a small pinch", "it'll feel tight for a moment",
              "you might feel a bit dizzy afterwards", "the gel is a bit cold", "this won't hurt"]
ABILITY_Q = ["how far could you walk until you got breathless?", "how long can you stand for?",
             "can you manage the stairs at home?", "are you able to walk on the flat without stopping?",
             "how many stairs can you climb before you have to stop?", "can you still do your own shopping?",
             "are you managing to get dressed by yourself?", "can you lift the kettle okay?",
             "how far could you walk a year ago?", "can you sleep lying flat?", "are you able to bend down to your shoes?",
             "can you raise your arm above your head at all, or does it stop you?", "how long can you sit before it aches?",
             "can you walk without a stick?", "have you been able to work with your back like this?"]
TOPIC_Q = ["the cough, is it dry or chesty?", "headache, is it there all day?", "and the rash, is it itchy?",
           "the pain, does it move anywhere?", "breathing okay at night?", "vomiting, how many times?",
           "cough, any phlegm with it?", "swelling, is it both legs?", "the dizziness, how long does it last?",
           "temperature, have you measured it?", "sleep, how's that been?", "bowels, any change?"]
NARRATION = ["just having a listen to your chest", "just taking a look in your ears now", "and now just feeling your tummy",
             "so just pressing here", "listening to your heart now", "looking at your throat, it's a bit red",
             "just checking your pulse", "okay, just feeling for the glands", "now checking the other side",
             "taking your blood pressure now", "just tapping on your back", "feeling around the joint",
             "having a look at the back of your eye", "now listening at the back", "just examining the knee"]
TALK_PROCEDURES = [
    "ask a handful of questions", "ask you some personal questions", "go through a few yes or no questions",
    "run through some quick questions", "ask a bit about your sexual health", "talk to you on your own for a moment",
    "speak to you alone", "carry on with the appointment over the phone", "record our conversation",
    "use this app to help me take notes", "have a nurse in the room with us", "tell my colleague about your case",
    "discuss your case with the team", "ask about your mood", "go over your medical history", "carry on without video",
    "take a few notes while we talk", "ask your mum a couple of questions", "have our trainee listen in",
]
PLAN_LEADS = ["i'm going to", "i'd like to", "i just want to", "i'm just gonna", "let me", "i'm just going to", "i'll",
              "we're going to", "i'd just like to", "i want to", "now i'm going to", "i need to"]
CONSENT_TAILS = [", if that's all right.", " if you don't mind.", ", is that okay with you?", ", okay?",
                 ", would that be okay?", " if that's okay with you.", ", is that alright?", ", if that's okay?",
                 " if you're okay with that.", ", are you happy with that?", ", is that okay?", ", alright?"]
CONTEXT_ASKS = [
    "i'm using a {d} to help with my notes today, is that okay with you?",
    "we've got a {d} running to help with the paperwork, are you happy with that?",
    "i'd like to use a {d} during our chat, would that be okay?",
    "just so you know, there's a {d} recording this, is that alright with you?",
    "i'll be using a {d} today so i can focus on you, are you okay with that?",
]
DEVICES_REC = ["recording device", "dictation app", "voice recorder", "note-taking app", "computer program", "microphone"]
TREAT_AGREE = ["try a course of antibiotics", "start the new inhaler", "have the flu jab today", "go on the waiting list for physio",
               "see a specialist about this", "have some counselling", "try a stronger painkiller", "be referred to the hospital",
               "have a blood test this week", "switch to a different tablet", "have a scan", "go ahead with the operation",
               "try the cream first", "come in for a face to face appointment", "have the coil fitted", "start on statins"]
TREAT_AGREE_FRAMES = ["are you happy to {t}?", "would you be happy to {t}?", "are you okay to {t}?",
                      "would you be willing to {t}?", "how would you feel about agreeing to {t}?", "are you alright to {t}?",
                      "if you're okay with it, we can {t}.", "if you're happy to, we'll {t}.", "do you agree to {t}?",
                      "would you consent to {t}?"]
PROCEED_ASKS = ["are we okay to carry on?", "are we okay to start?", "is it okay to carry on?", "happy to go ahead?",
                "are you happy to continue?", "are you okay to continue the call like this?", "okay to get started?",
                "are you happy for us to continue?", "is it alright to start the examination now?",
                "are you happy for me to carry on?", "can we carry on?", "is it okay to go ahead now?"]
EXPLAIN_OKAY = ["the tablets can make you a bit sleepy, okay?", "it's probably a virus, okay?", "your bloods are fine, okay?",
                "this is quite common, okay?", "the results take a week, okay?", "it should settle down, okay?",
                "that's nothing to worry about, alright?", "it's just a muscle strain, okay?",
                "we'll know more after the scan, okay?", "it's not serious, alright?"]
CONDITIONS = ["if it's not better in a week", "if you get any worse", "if the pain comes back", "if you get a temperature",
              "if it spreads", "if you're still struggling by friday", "if the swelling doesn't go down",
              "if you notice any blood", "in the meantime", "until then", "if you're worried at all", "over the next few days"]
CONTINUE_INSTR = ["keep doing that", "keep that up", "carry on doing the exercises", "keep going with the stretches",
                  "carry on with what you're doing", "keep using the cream", "stick with the diet"]
