"""The forms that direct the listener (INSTRUCTION): imperatives, "i want you to", "you should",
advice in the clinician's voice, doses, conditions then a direction, safety-netting. One regular
expression per form, over text already normalised by rules.normalise. Pure: no I/O."""
from __future__ import annotations

import re

from services.gsd.rule_words import ACT, BARE_GO, LEAD, LEAD_BUT

IMPERATIVE = re.compile(LEAD_BUT + r"(?:" + ACT + r"\b(?! you\b)(?!'s)(?! care\b)(?! your time\b)(?! it from there\b)(?:(?<=relax)|(?<=breathe)|(?<=swallow)|(?<=squeeze)|"
                         r"(?<=push)|(?<=pull)|(?<=stand)|(?<=sit)|(?<=lie)|(?<=bend)|(?<=avoid)|(?!,))"
                         r"(?! (is|are|was|can|will|might|should|helps|has|makes|gets|causes|seems|does|did|sounds|feels|started)\b)(?!-)"
                         # a verb-looking word heading a noun phrase: "increase stool burden means", "ice and rest makes it",
                         # "dry cough", "lower mood"
                         r"(?!( [a-z]+){1,2} (means|makes|made|helps|helped|seems|sounds)\b)(?!(?<=dry) (cough|skin|eyes?|mouth|throat)\b)"
                         r"(?!(?:(?<=dry)|(?<=lower)|(?<=clean)|(?<=empty)|(?<=fast))\W*$)"
                         r"(?!(?<=lower) (mood|back|abdomen|abdominal|belly|tummy|chest|risk|levels?|energy|part)\b)"
                         r"(?!(?<=rest) of\b)(?!(?<=come) and go\b)(?!(?<=try) not to (worry|panic|stress)\b)(?!(?<=step) in the right direction\b)"
                         r"(?!(?<=look) at (your|his|her|the) (vital|vitals|labs?|results?|x-?rays?|scans?|bloods?|chart|notes|records?|images?|"
                         r"echo|ecg|mri|ct)\b)(?!(?<=ring) finger\b)(?!(?<=keep|bear) in mind\b)(?!(?<=repeat) that\b)"
                         r"(?!(?<=change) in\b)(?!(?<=head) and\b)(?!(?<=go) (right )?ahead( go ahead)?(\W+(sorry|then|please))*\W*$)(?!(?<=go) from there\b)"
                         r"(?!(?<=go) ahead and (just )?(do|have|take) (a|an|the|my) (quick |brief |full |physical |little )*(exam|"
                         r"examination|physical|look|listen|feel|assessment|check)\b)"
                         # "massage and scar gel will help": a remedy named, not a direction
                         r"(?! and [a-z ]{1,30}\b(will|can|should|may|might|would) help\b)"
                         # "just take a listen to your chest": the clinician's own look, "I'll" dropped
                         r"(?!(?<=take|have) a (quick |little |closer |good )?(listen|look|feel|peek) (to|at|in|inside|into) (your|his|her)\b)"
                         # "cough, okay, is it a dry cough?": a topic named, then the question
                         r"(?! (ok|okay),? (is|are|do|does|did|how|what|when|where|any)\b)"
                         r"(?!(?<=call) me (what|by|that)\b)(?:(?<=call)|(?<=ring)|(?<=phone)|(?<=text)|(?<=email)|(?<=contact)|"
                         r"(?! me\b(?! (a|an|your|with|where|how|both|one|two|three|first|again|carefully|closely|the (other|good|bad|back|front|palm|top|inside|sole|bit|area|"
                         r"spot|part)|towards|away|down|up|as|when|while)\b)))"
                         r"(?! me (one|a) (quick |little |short )?(moment|minute|second|sec)\b)(?! on\b(?! (your|the|my|his|her|their|it|this|that|both|one|each|all|top|"
                         r"tiptoes?|heels?|toes|half|one|two|me|up|over)\b))"
                         r"(?:(?<=call)|(?<=ring)|(?<=phone)|(?<=text)|(?<=email)|(?<=contact)|(?<=let)|(?<=send)|(?<=show)|"
                         r"(?<=give)|(?! us\b))"
                         r"|have (?!a (quick |little |closer |good )?(listen|look|feel|peek) (to|at|in|inside|into) (your|his|her)\b)"
                         r"(?!(a|an) (good|great|nice|lovely|safe|happy|wonderful|sense|idea|feeling)\b)(?!a (couple|few) (more )?(questions|things)\b)"
                         r"(a|an|some|sips|another|nothing|plenty|one|two|"
                         r"more|someone)\b|do (the|a|some|this|that|it|your|ten|both|these|those|them|five|three|exactly|another)\b(?![^.!]*\?)"
                         r"(?! (quick |brief |full |physical |proper )*(exam|examination|physical|assessment|check)\b)"
                         r"|let me (have|see) (your|a|the)\b|let me see you " + ACT + r"\b"
                         r"|see (the|your|a|our) (nurse|gp|doctor|dentist|optician|pharmacist|physio|practice|team|specialist)\b"
                         r"|(carry on|cock|bear down|let go|pace yourself|unlock)\b(?! you\b)(?!'s)"
                         r"|see if you can (" + ACT + r"|feel|see|hear|reach)\b"
                         # "shoes and socks off, please", "this way, please": the verb left out
                         r"|(your )?(shoes|socks|shirt|top|jacket|coat|trousers|jumper|glasses|mask|sleeve)( and (your )?(shoes|socks|"
                         r"shirt|top|jacket|coat|trousers|jumper|glasses|mask|sleeve))? (off|up)(,? (for me|please))*\W*$"
                         r"|this way(,? please)?\W*$"
                         r"|let (me|us) know( straight away| right away| immediately)? (if|when|whether|as soon as)\b(?! (i|we) (can|could|should)\b)(?! you('ve| have) (ever|been|had|experienced|noticed|felt)\b)"
                         r"(?! you (need|want) (a|to take a) (break|rest|moment|minute|second|breather)\b)"
                         r"|(tell me|tell us|tell (the|a|your) (nurse|doctor|gp|pharmacist|midwife|team)|let me know)( straight away| right away| immediately)? (when|if|whether|as soon as|the moment) (you|it|this|that|the \w+|they|i|anything( i do)?)( [\w']+){0,2} (can |start to )?(feel|"
                         r"feels|see|sees|hear|hears|hurts?|is|are|gets|becomes|goes|changes|disappears|stops|moves|"
                         r"sounds|touch\w*)\b)")
# what is left of an instruction repeated on the other side, or in a breathing rhythm
ELLIPSIS = re.compile(r"^(?!.*\bthank)" + LEAD + r"(?:now |and |then |right )*(?:(the|your|on the|with the|same (thing )?(on|with) "
                       r"(the|this|your)) (other|opposite) (side|hand|arm|leg|foot|eye|ear|knee|way|one)|"
                       # "now the right leg" moves the exam on; "the right knee, yeah." alone names where it hurts
                       r"(?:(?<=now )|(?<=then ))(the|your|on the|with the|on your) (left|right) (side|hand|arm|leg|foot|eye|ear|knee|one)|"
                       r"once more|one more( time)?|(and )?again( with [a-z ]+)?|in through your (nose|mouth)[a-z ]*|"
                       r"(and )?(in|out)(,? and (in|out))*|other side|same (thing|again|movement|exercise|one)( on| with)?"
                       r"( this| that| the other| your (left|right|other))? ?(side|arm|leg|hand|foot|one)?|"
                       r"(one more|another|a|big|deep|nice|last)( big| deep| nice| last| good| small| slow)* (breath|"
                       r"cough|squeeze|push|one|breaths)( in| out)?( and (hold|relax|out|in|blow)[a-z ]*)?( through your (mouth|nose))?(,? nice and (deep|slow|easy))?)"
                       r"( for me| please| too| as well| now| again)*[.!]?$|^(?:and |now |right )+(the )?(same|other) "
                       r"(thing|movement|side|hand|arm|leg|one)\b(?! (is|was|looks|seems|feels)\b)(?![^.!]*\?)")
DONT = re.compile(LEAD_BUT + r"(don't|do not|never|try not to|make sure|be sure|remember to|try to)\b"
                   r"(?!\W*((ok|okay|alright)\W*)?$)"  # "never, okay." answers; it directs nothing
                   r"(?! (worry|be sorry|apologi[sz]e|mind me|panic|(need|have) to worry|recall|remember|know|think|like|believe|care|understand|"
                   r"be (too |so |overly |unduly )?(worried|scared|afraid|alarmed|nervous|concerned|embarrassed)|feel (bad|guilty|silly|embarrassed))\b)"
                   r"(?!(?<=never) (had|been|was|were|did|got|noticed|seen|heard|felt|experienced|ever|that's|i|it's|really|before)\b)"
                   r"|" + LEAD + r"(no [a-z]+( at all)? until (a|an|one|two|three|\d+|you|after|the)\b|no [a-z]+( [a-z]+)? for (at least |another |the next )?(a|an|one|two|three|four|five|six|\d+|a few|a couple of) "
                   r"(days?|weeks?|months?|hours?)|nothing (to eat|to drink|by mouth|but water)( or drink)?( please)? (after|from|before|until|for)?)\b")
# "so could you start by telling us about the headaches?" asks for information
_NOT_INFO = r"(?!(?<=start) (by|with|off by) (telling|explaining|describing|talking|saying|letting|giving|going through)\b)"
POLITE = re.compile(r"(?<!what )(?<!how )(?<!where )(?<!when )(?<!who )(?<!which )(?<!why )"
                    r"\b(can|could|would|will|can't)( you| ya),?( please| just| now| maybe| quickly| also| like| sort of| kind of| both| possibly| perhaps| kindly)*,? "
                     + ACT + r"\b(?! me (through|your|a (bit|little))\b)(?! (at|on) (home|night|all|your own)\b)"
                     r"(?! (it )?without\b)" + _NOT_INFO + r"|\bwould you be so kind as to\b|\b(could|can|may) (i|we) (just )?ask you to (?!(tell|describe|explain|talk|say|think|confirm|spell|repeat)\b)")
WANT_YOU = re.compile(r"\b(i'd (still |really |also )?like|i would (still |really |also )?like|i'd rather|i would rather|i (really |just |certainly |definitely |do |also |still |actually )*want|i need|we (really |also |do |definitely )*want|i'm going to need|i'm gonna need|i'm going to want|i'm gonna want|i would want|i'm going to get|i am going to get|i'll get|"
                       r"(can|could|may) (i|we) (just )?get|if (i|we) (can|could) (just )?get|"
                       r"i'm gonna get|i'm gonna just get|i'm going to just get|i'll just get|let's get|we'll get|i'm just going to get|i'll have|i'd love|"
                       r"i really need|i just need|"
                       r"i'm going to ask|i'm just going to ask|i'll ask|we'll ask|we will ask|we're going to ask|i ask|we ask|i'd ask|we'd ask|"
                       r"(i'm|we're|i am|we are) going to have to ask|(i'm|we're) gonna have to ask|we need|we want|i'd want|"
                       r"i wanna get|i want to get|would (really )?like|(i|we)('ll| will| would| do)? (require|request)) you( just)? to\b"
                       r"(?! (just )?(tell|describe|explain|talk|say|think|know|understand|be aware|be (honest|truthful|open))\b)"
                       # "we ask that you and everyone at home isolate"
                       r"|\b(i|we)('d| would| do)? (ask|request) that you\b(?! (just )?(tell|describe|explain|talk|say|think|know|understand)\b)"
                       # "what you'll want to do is ...", "what we'll do is, you'll go ..."
                       r"|\bi (don't|do not) want you (to )?(" + ACT[1:-1] + r"|[a-z]+ing)\b"
                       # "i'd rather you stay off it", "i do want you resting it"
                       r"|\bi('d| would) rather you( just)? (" + ACT[1:-1] + r"|see|go)\b|\bi( really| do| just)? want you (walking|resting|using|taking|"
                       r"doing|wearing|keeping|drinking|eating|moving|exercising|stretching|icing|elevating)\b"
                       r"|\bwhat (i'd like|i want|i need|we need|i'll get|i'm going to get) you to do\b|\bwhat (i|we)('d| would) (have|get) you (to )?do is\b|\bwhat you"
                       r"('ll|'re going to|'re gonna| will| need to| want to| wanna| should| have to)( want to| wanna| need to| have to)?"
                       r" do( now| next| tonight| first| then| at home)? is\b|\bwhat you('ll| will)? need( to do)? is\b|\bwhat we('ll| will|'re going to) do is,? you('ll| will)\b")
IF_YOU_COULD = re.compile(r"\b(are you|would you be) able to (just )?" + ACT + r"\b[^?]*\bfor me\b|"
                          r"\bif you('ll| will| wanna| want to|'d like to|'d just like to)( just| please| now)* " + ACT + _NOT_INFO + r"|"
                          r"\b(do you|d'you|you) (want|wanna)( to)? (just )?" + ACT + r"\b[^?]*\bfor me\b|"
                          r"\bif you (could|can)( just)* tell me (when|if|whether) (you|it)( can)? (feel|see|hear|hurts)|\bif you (could|can|would|wouldn't mind|'d like to|would like to|'d just like to|"
                           r"would just like to)( just| please| now| maybe| both| all| like| sort of| kind of|,)* " + ACT + _NOT_INFO
                           + r"(?!(?:(?<=remember)|(?<=recall))\W*$)|^(?:(?:and|so|right|okay|ok|now|"
                           r"just|mum|dad)[,]?\s+)*if you (just )?(pop|hop|slip|lie|sit|roll|pull|give|stand|turn|lean|"
                           r"jump|take|bring|hold)\b(?![^?]*\b(does|do|did|is|are|was|has) (the|it|that|this|your|you)\b[^?]*\?)")
MIND_ING = re.compile(r"\b(would|do|will) you mind (by )?(just |quickly )?(?!telling|starting|explaining|describing|"
                       r"repeating|spelling|confirming|giving me your|saying|answering|sharing|talking)\w+ing\b")
# verbs of state or perception: "you should be fine", "you need to know" direct no action (an adverb is no verb:
# "you should really be fine" must not backtrack to "really")
STATIVE = (r"(?!(?:just|also|really|definitely|actually|still|be|feel|know|expect|notice|see(?! (the|a|an|your) (er|gp|doctor|nurse|specialist|dentist|optician|physio|"
            r"pharmacist|a&e|a and e|emergency|urgent|consultant|surgeon))|have (the|your|those|these|them|it|all the) (results?|tests?|"
            r"bloods?|letter|report|scan|information|info|details|number)|worry|hear|find|think|understand|remember that|realise|realize|"
            r"tell|talk(?! to (?!me\b))|describe|explain|say|ask|excuse|forgive|bear with|get (a|an|the|your|those|these|some|any) (letter|call|text|message|appointment|results?|email|"
            r"invite|invitation|leaflet|phone call))\b)")
YOURE_GOING = re.compile(r"(?<!how )(?<!what )(?<!when )\byou're (just )?(going to|gonna) (" + ACT + r"\b.*\bfor me\b|"
                         # an exam step: "you're going to tap just below your thumb"
                         r"(tap|press|push|lift|raise|bend|squeeze|hold|touch|point|follow|turn|blow) |breathe (in|out)\b|(want to |wanna |need to )?(take|use|apply|put|start|"
                         r"inject|spray|stop|do) (one|two|a|an|the|it|this|these|them|some|that)\b|"
                         r"(keep|continue) (taking|using|on|with|doing)\b|start (taking|using|on|with) (the|your|a|an|one|two|\d+)|(have|need) to (take|stay|keep|avoid|rest|stop|wear|use|come|"
                         r"book|call|ring|drink|cut|isolate|start)\b)")
SHOULD = re.compile(r"(?<!do )(?<!did )(?<!would )(?<!before )(?<!until )(?<!when )(?<!if )(?<!whenever )(?<!unless )"
                     r"(?<!don't think )(?<!not sure )(?<!what )(?<!whether )(?<!everything )(?<!anything )"
                     r"\byou(?:'ll|'d|'ve)?( really| also| just| definitely| probably| still| do also| do)? (should|need to|must|have to|will need to|"
                     r"ought to|got to|gotta|might want to|may want to|want to|would need to|"
                     r"will have to)( just| also| really| definitely| actually| try to| keep| still)* (?!you\b)" + STATIVE
                     + r"[a-z]+|\byou (should|need to|must) (really |also |still )?be (wearing|taking|using|doing|keeping|drinking|eating|resting|"
                     r"walking|moving|exercising|applying|icing|elevating)\b|\byou (shouldn't|should not|mustn't|must not)( really| just)? " + ACT + r"\b")
# a permissive directive at a clause start: "you can close your gown now", "you can call us"
# "how about if you stand up" in an exam directs (a weak form: "how about if you press, does it hurt?" asks)
YOU_CAN = re.compile(r"^" + BARE_GO + LEAD + r"(?:(?:but|or)\s+)?(?:how about if you (just )?|you can (just |also |then |go ahead and |keep on |carry on |continue )?"
                      r"(?=carry on|up (the|your) dose)|you could,? (also |just |always |either )*(?=(take|try|use|apply|keep (using|taking)|get|put|buy|pick up|leave|book|call|ring|contact|go)\b)|"
                      r"you can (just |also |certainly |definitely |still |actually |then |either |go ahead and |keep on |carry on |continue )?)(carry on|up|"
                      + ACT[1:] + r"\b(?! you\b)(?! (dehydrated|worse|sick|ill|infected|tired|better)\b)"
                      r"(?!(?<=get) (a|an) ([\w-]+ )?(infection|rash|reaction|disease|side effects?)\b)"
                      r"(?!(?<=get|buy) (that|it|them|this|these|those)( [\w-]+)?,? (over the counter|(at|from) (any|the|a|your|most) (pharmacy|pharmacies|chemist|chemists|drugstore|supermarket)))"
                      r"(?!(?:(?<=get)|(?<=buy)|(?<=drop)) ([\w-]+ ){1,3}(at|from) any\b)"
                      r"(?!(?<=take) (it|them|this|these|that) with or without)")
# "go ahead and <act>" addressed to the listener (not "let's / i'll go ahead and ...")
GO_AHEAD = re.compile(r"(?<!let's )(?<!let me )(?<!'ll )(?<!gonna )(?<!wanna )(?<!to )(?<!can )(?<!will )(?<!i )(?<!we )"
                       r"(?<!'ll just )(?<!gonna just )(?<!wanna just )(?<!to just )(?<!i just )(?<!we just )(?<!let's just )"
                       r"\bgo ahead and (just )?" + ACT + r"\b(?! you\b)")
MEDICATION = re.compile(r"((?<!doesn't )(?<!does not )(?<!as long as you )(?<!if you )(?<!that you )(?<!like you )"
                         r"\b(take|use(?! of\b)|apply|put(?! (?:you|him|her|them) on\b)|spray)\b.{0,40}|"
                         r"(?<!you )(?<!i )(?<!we )(?<!they )(?<!he )(?<!she )(?<!to )(?<!just )(?<!would )(?<!could )"
                         r"\bhave\b[^,.?]{0,40})\b(tablets?|pills?|capsules?|cream|"
                         r"drops|spray|inhaler|puffs?|dose|times a day|twice a day|once a day|(once|twice|three times|four times) daily|every \w+ hours|"
                         r"with food|before bed|at night|in the morning|before (meals|intercourse|sex|exercise)|after (meals|eating))\b")
# a dose said on its own: "two tablets in the morning", "one puff twice a day"
DOSE = re.compile(r"^(?:(?:so|and|then|okay|ok|just|yeah)[,.]?\s+)*(one|two|three|four|half a|a|\d+) (tablets?|pills?|capsules?|puffs?|"
                  r"drops?|sprays?|teaspoons?|spoonfuls?|sachets?)( of [a-z]+)?( (in|into|up) (each|both|the|your|one) (eye|eyes|ear|ears|nostril|nostrils))?,? (in the morning|at night|twice|once|three times|"
                  r"four times|every|a day|daily|before|after|with food)\b|"
                  r"^(?:(?:so|then|okay|ok|just|yeah|right)[,.]?\s+)*(?!(she|he|they|i|you|we|it|mum|dad|that|this|there|order|ordering|prescribe|prescribing|refill|dispense|sig|rx|and)\b)(?![^?]*\?)([a-z]+ ){0,2}"
                  r"(one|two|three|four|five|six|seven|eight|nine|ten|twelve|fifteen|twenty|thirty|forty|fifty|eighty|half a|\d+(\.\d+)?)"
                  r"( point [a-z]+( [a-z]+)?| and a half| hundred| five)? (tablets?|pills?|capsules?|puffs?|drops?|sprays?|"
                  r"milligrams?|mg|mls?|micrograms?|units?|of them)\b( [\w-]+){0,5} (twice|once|three times|four times|every \w+|a day|daily|"
                  r"in the morning|at night|at bedtime|up to|morning and (night|evening))\b|"
                  r"^(?:(?:so|and|then|okay|ok|yeah|right)[,.]?\s+)*(that's|that is) (one|two|half a) (tablet |pill |puff )?(in the morning|at night|twice|once)\b(?![^?]*\?)")
# "let's" with a body action is the listener's action ("let's take a deep breath"); with a look or a
# test it is the clinician's plan ("let's take a look at your labs")
LETS = re.compile(LEAD + r"(?:but,? )?let's (have you|get you\b(?! (checked|set up|seen|booked|sorted|referred|started|on|some|an?|the)\b)|sit you|pop you|see you (stand|walk|move|lift|raise|bend)|"
                   r"(all |just |now )*(take (a|another|one more) (deep |big |nice |slow )*breath|breathe|sit (up|forward|back)|avoid|"
                   r"cut (down|back) on|stay away from|"
                   r"stand( up)?|lie (down|back|flat)|roll (over|onto)|bend|walk|relax|raise|lift|turn (your|over|onto)|"
                   r"move your|try (that|it) again|do (that|it) again|have a (go|try) (at|with))|"
                   # "let's try and keep yourself hydrated": "yourself" makes it the listener's act
                   r"(?=.*\byourself\b))")
# "i would (strongly) recommend", "we do advise", "i would, suggest"
_ADVISE = (r"(?:\b(we|i|i'll|i will)('d| would| do)?(,? (?:always|strongly|probably|definitely|really|also|just|certainly))*,? (recommend|suggest|advise|encourage)"
           r"|\bi'm (recommend|recommending|suggesting|advising))")  # "i'm recommend you get the jab": a recogniser's "i'd"
RECOMMEND = re.compile(r"(" + _ADVISE + r"( that)? you( just)?( to)? "
                        r"|\bwhat (i|we)('d| would)? (suggest|recommend|advise) is( that)? you( just)? "
                        r"|\b(number (one|two|three)|the best (course of action|option|plan|treatment|thing to do|way to (manage|treat|deal with|handle|help) (it|this|that|them)( right now| for now| at home)?)|one (method|option|way|thing you can do)|the (first|main|best|most important|important|key|other|next) thing( which is important| that is important)?"
                        r"( to do| you can do| you should do| (i|we)('d| would) (try|suggest|recommend))?|^(so )?(first|second|next)"
                        r"|(the )?things you can do( [a-z]+){0,6}),? (is|would be|are)( to| just|,| you know,?)* "
                        r"|\b(it is|it's) (recommended|advised|(very |really )?(important|essential|vital)) (that you|for you to) "
                        # "it's really gonna be important for you to keep the leg raised"
                        r"|\b(it is|it's)( really)? (going to|gonna) be (really |very )?(important|essential|vital) (that you|for you to) "
                        # "it will be important to still stay off work": said of the listener's next days
                        r"|\b(it will be|it'll be) (very |really |especially )?(important|essential|vital) (for you )?to( still| also| really)? "
                        r"(?=(stay|self[- ]isolate|isolate|rest|keep|avoid|drink|take|use|wear|stop|come back|call|ring|contact)\b)"
                        # "i would advise you to see a gp": seeing someone is the listener's act here
                        r")(\w+ )?(?:" + ACT + r"|see (a|an|the|your|someone|somebody|them|him|her|us|me)\b)")
HAVE_YOU = re.compile(LEAD + r"(i'll |we'll )?have you (just )?" + ACT + r"\b(?![^?]*\?)[^?]*\bfor me\b|"
                      r"\b(i'm( just)? going to|i am( just)? going to|i'll|i will|i'm( just)? gonna|we'll|we will|"
                       r"we're going to|we're gonna|i want to|let's|i'd like to)( just| also| then)? (have|get) you (to )?(?!set up\b)"
                       r"(see|follow up|return|do|" + ACT[1:] + r"\b|"
                       # "and have you continue to watch your diet, okay?", "let me have you bend it": a base form, so
                       # no question ("have you tried ...?")
                       r"(^|, )(?:(?:and|so|then|now|okay|ok|alright|all right)[,]?\s+)*(?:(?:and|so|then|now) |let me )have you "
                       r"(just )?(continue|keep|start|stop|try|use|take|lie|sit|stand|bend|walk|follow|squeeze|push|lift|raise|"
                       r"turn|roll|open|swallow|drink|eat|avoid|rest|wear|apply|book|call|see|watch|move|point|touch|relax|lean|"
                       r"breathe|cut|limit|check)\b|"
                       # "have you return in a year", "have you follow up with us in a month": no question
                       + LEAD + r"have you (just )?(return|continue|schedule|book|follow up|come back)\b(?![^?]*\?)")
_NO_INV = r"(?! (does|do|did|is|are|was|were|has|have|had|can|could|will|would)\b)"
_ADVERBIAL = (r"|in the interim|for the time being|from now on|going forward|until then|for the moment|on your way out|"
              r"before you (leave|go)|in the (morning|evening|afternoon)|at (night|bedtime)|tonight|tomorrow|(each|every) (morning|night|day)")
COND_IMP = re.compile(r"^(?:(?:and|so|but|okay|ok|um|now|alright|yeah|you know|well)[,]?\s+)*(if|when|once|after|until|in the meantime|meanwhile|"
                       r"otherwise|whenever" + _ADVERBIAL + r")\b" + _NO_INV + r"[^,]*, (then |just |please |definitely |certainly )?" + ACT + r"\b(?! you\b)|"
                       r"^(?:(?:and|so|but|okay|ok|um|yeah|you know|well)[,]?\s+)*(if|when|once|after|until|in the meantime|meanwhile|otherwise|"
                       r"whenever" + _ADVERBIAL + r")\b" + _NO_INV + r"[^.?!]*?, (then |just |please )?(" + ACT + r"\b(?! you\b)(?!,)|don't|do not|have (a|an|some)\b)"
                       r"(?![^.!]*\?)|"
                       r"\b(now|then) (just )?" + ACT + r"\b(?! you\b)[^.?!]{0,40}\bfor me\b|"
                       r"(?<!i'll )(?<!we'll )(?<!he'll )(?<!she'll )(?<!they'll )\b(do )?come (back )?and see (me|us)\b|"
                       # "if it's no better, please see someone again"
                       r"\bplease (do )?(go and )?see (someone|somebody|a|an|the|your|us|me)\b|"
                       r"\b(and|so) (then )?just (try to|make sure|remember to)\b|"
                       r"^(?:(?:and|so|but|okay|ok)[,]?\s+)*(if|when|once) (?![^.?!]*\b(what|which|where|who|why|did)\b)(it|you|things|this|that|the \w+|your \w+)( [\w']+){1,12} "
                       r"(go (to|straight)|call (us|me|nine|999|111|an ambulance|the)|ring (us|me|nine|999|111|the)|come (back|in|and see)|"
                       r"book (an|a|another)|stop (taking|using)|see (your|a|the) (gp|doctor|pharmacist|nurse))\b|"
                       r"^(?:(?:and|so|but|okay|ok)[,]?\s+)*(in the meantime|meanwhile|for now|until then|from now on|going forward) (just )?(try to )?"
                       + ACT + r"\b(?! you\b)|"
                       r"^(?:(?:and|so|okay|ok)[,]?\s+)*(the|your) [a-z]+( [a-z]+)? (you )?(take|use|apply|put|spray|inject|drink|swallow) (it|them|one|two)\b|"
                       r"^(?:(?:and|so|but|okay|ok)[,]?\s+)*(when|once|after) you (get|go|come) (home|back|in|up)\b,? (then |just |please )?" + ACT + r"\b(?! you\b)|\bkeep doing what you're doing\b|"
                       r"^(?:(?:and|so|but|okay|ok)[,]?\s+)*(if|when|once|whenever|after|before)\b[^,.?!]{3,60}? (just|then) " + ACT
                       + r"\b(?! you\b)")
SAFETY_NET = re.compile(r"(?<!can always )(?<!need to )(?<!have to )(?<!going to )(?<!i'll )(?<!we'll )(?<!i will )(?<!we will )(?<!gonna )(?<!i can )(?<!we can )(?<!i could )\b((call|ring|dial|phone) (999|911|111|one one one|nine nine nine|an ambulance|the (crisis|out of "
                         r"hours|surgery|practice|clinic|office|ward|helpline|number|team))|(go|head|come) (straight )?(to|into) "
                         r"(a and e|a&e|the er|the emergency|casualty|the hospital|urgent care)|make (another|an|a follow-up) "
                         r"appointment|(give us|give me) a (call|ring|bell)|ring us|call us|bring (her|him|them) (back|in))\b"
                        # "if it spreads you get in touch with the surgery", "you ring us once the swab is back"
                        r"|(?<!if you )(?<!when you )(?<!once you )(?<!until you )(?<!can you )(?<!could you )(?<!did you )"
                        r"(?<!have you )(?<!will you )(?<!would you )(?<!do you )(?<!should you )(?<!before you )(?<!after you )"
                        r"\byou,? (get|getting) (back )?in (touch|contact)( back)?,? (again |back )?with (us|me|the (surgery|practice|clinic|"
                        r"office|team|ward))\b|(?<!if )(?<!when )(?<!once )(?<!can )(?<!did )(?<!will )(?<!would )(?<!do )(?<!should )"
                        r"\byou (contact|ring|call) (us|me)\b(?! (back|later)\b)"
                        r"|\b(don't|do not|never) hesitate to (call|ring|phone|contact|come|get in touch|let (us|me) know)\b"
                        r"|(?<!to )(?<!i'll )(?<!we'll )(?<!i will )(?<!we will )(?<!i can )(?<!we can )(?<!i'd )(?<!we'd )"
                        r"\blet your (doctor|gp|nurse|pharmacist|midwife|team|consultant|surgeon|dentist|specialist) know\b")
# advice given as what the clinician would do in the listener's place
# "we'd like to see you in six weeks", "i wanna see you again next week": a visit asked for (rules.matches takes it in
# turns of under 20 words only; in a long plan it is incidental to the main act)
SEE_AGAIN = re.compile(r"\b((i'd like|i want|i would like|we'd like|we want) to|(i|we) wanna) see you (again |back )?"
                       r"(in (a|an|about|one|two|three|four|five|six|\d+)|next (week|month|year|monday|tuesday|wednesday|thursday|friday))\b")
I_WOULD = re.compile(
    # "why don't you cut back to one a day" (not "why don't you tell me ...": information), "do give me a call"
    r"^(?:(?:so|and|but|okay|ok|well|maybe|all right|alright|right|yeah|now)[,.]?\s+)*why don't you (just )?(?!tell|say|describe|explain|talk|think)" + ACT + r"\b|"
    r"(^(?:(?:so|and|but|okay|ok|well|yeah)[,.]?\s+)*|, )do (give|call|ring|let|come|take|try|keep|book|contact|get in touch)\b(?! care\b)|"
    # a clinician's "yes, please do (so)" tells the patient to go on with what they offered to do
    r"^(?:(?:oh|yes|yeah|yep|sure|okay|ok|of course|absolutely)[,.!]?\s+)*please do( so| that| it)?(,? (yeah|yes|thanks|thank you))?\W*$|"
    # "feel free to contact us", "i wouldn't take that"
    # "if it's no better in a fortnight i want to see you again, okay?"
    r"^(?:(?:and|so|but|okay|ok|um|well|yeah)[,]?\s+)*(if|when)\b[^?]{0,80}\b(i|we) (want to|wanna|would like to|'d like to|'ll want to) see you (again|back)\b|"
    # "we'd like to see you use the spray twice a day": the listener's action, not a visit
    r"\b(i'd like|i would like|i want|we'd like|we want) to see you (take|taking|try|use|do|get|keep|start|stop|cut|lose|"
    r"eat|drink|exercise|walk|book|make)\b|"
    r"\bfeel free to (reach out|call|contact|ring|get in touch|come back|email|message)\b|"
    r"\bi (wouldn't|would not) (take|use|eat|drink|lift|drive|go|stop|start)\b|"
    # "i would recommend a warm bath at night", "i'd suggest, if you can, you rest it": advice in the clinician's
    # voice, unless it names the clinician's own plan ("i'd suggest we repeat the bloods", "what i'd recommend is ...")
    r"(?<!what )\bi('d| would)( always| strongly| probably| definitely| really| also| just)* (recommend|suggest|advise)\b"
    r"(?!(,? (that|what|is))*,? (we|i|i'd|we'd|us)\b)(?! (against|it|that|this|them|those|him|her)\b)(?![^.!]*\?)|"
    # "i'd advise you taking some time off", "we recommend getting the jab yearly"
    + _ADVISE + r"( you)? (taking|using|trying|getting|having|doing|keeping|staying|avoiding|stopping|starting|cutting|drinking|"
    r"eating|going|seeing|booking|calling|wearing|applying|resting|isolating|self-isolating|self isolating|quarantining|"
    r"limiting|reducing|increasing|elevating|icing|exercising|monitoring)\b|"
    # "i would just avoid dairy", "i would take ibuprofen regularly" (not "i would take a look")
    r"\bi('d| would),?( just| probably| definitely| really| still| strongly| also)* (avoid|continue(?! (you|him|her|them) on\b)|"
    r"try (to|and) (rest|keep|avoid|stay|cut|get|drink|eat|arrange|book|see|ease)|use (a|an|some|the|this|that|[0-9])|"
    r"stay away|keep (taking|using|doing|going|on)|stop (taking|using|smoking|drinking|eating)|cut (down|back|out)|limit|"
    r"take(?! (a|an|the) (quick |closer |little |brief |good )?(look|listen|peek|history|moment|step|sample|swab|photo|picture)\b))\b|"
    r"\b(it's|it is|it might be|it may be|it'd be|it would be) (definitely |really |probably |well |also |still )*worth (you )?(using|taking|keeping|getting|going|coming|"
    r"booking|calling|ringing|seeing|giving (us|me) (a|the|your))\b|"
    r"\bwhat (i|we)('d| would)?,? (suggest|recommend|advise) is,? (that )?(you )?(definitely |just |probably |really )?([a-z]+ing|"
    + ACT + r")\b|"
    r"\bwhat (i|we)('d| would) do is,? (just )?(use|take|try|keep|stop|avoid|put|apply)\b|"
    r"\b(it's|it is|it would be|it'd be|it might be|it may be|it could be)( also| really| probably| definitely| very)* "
    r"(a good idea|best|worth|sensible|wise|useful|helpful|beneficial|advisable)( for you)? (to|that you|if you)( just| maybe| also)* "
    r"(see|contact|call|ring|keep|avoid|drink|rest|take|use|stay|stop|book|try|do (that|this|it))\b|"
    # "so keep an eye on your symptoms", "let's keep an eye on his temperature": the listener watches (not "we'll keep ...")
    r"(^|, |\bso |\band |\blet's |\bjust )(just )?keep an eye on (your|his|her|their) (symptoms|temperature|breathing|"
    r"blood pressure|sugars|blood sugars|weight)\b|"
    # "taking regular paracetamol would be beneficial", "reducing your salt intake could help": the listener's act as
    # the subject of the advice (not "giving you ...", the clinician's act, nor "the inhaler will help")
    r"(^|, )(?:(?:so|and|but|okay|ok|um|well|yeah|maybe|even|just|also|definitely|things like)[,]?\s+)*(taking|reducing|"
    r"cutting (down|back)|keeping|seeing|eating|drinking|using|avoiding|stopping|getting|having|resting|wearing|setting|"
    r"losing|limiting|staying|trying|elevating|icing|applying) (?!you\b)[^.?!]{0,80}?\b(would|could|will|might|may|should)"
    r"( really| definitely| also| probably| certainly| actually)* (help|be( really| very| quite)? (beneficial|a good idea|helpful|"
    r"useful|advisable|sensible|best))\b")
# soft advice in the middle of a turn: "and then for the pain you could also take ibuprofen", "then you can maybe
# try to cut back" (not "if you can take it", "what you can use", "so you can see", "options you can try",
# "medications you could take", "you know you can call me": a choice named or recalled)
SOFT = re.compile(r"(?<!if )(?<!when )(?<!whether )(?<!unless )(?<!so )(?<!that )(?<!what )(?<!where )(?<!how )(?<!which )"
                  r"(?<!options )(?<!things )(?<!something )(?<!anything )(?<!medications )(?<!medicines )(?<!know )(?<!like )"
                  r"\byou (could|can|might|may) (also |just |maybe |even |still |probably |definitely |certainly |actually )*"
                  r"(want to |wanna |try (to |and )?)?(take|use|try|apply|put|buy|keep|drink|avoid|stop|cut|rest|book|call|ring|add|"
                  r"contact|elevate|ice|bring|attend (a|an|the|your)|visit (a|an|the|your) (gp|doctor|pharmacy|pharmacist|walk-in|urgent|a and e|er)|"
                  r"go to (a|an|the|your) (gp|doctor|pharmacy|pharmacist|walk-in|urgent care|a and e|er|emergency))\b(?! (a|an|the) (look|listen)\b)"
                  # where to buy it, and "with or without food", inform
                  r"(?!(?<=buy) (that|it|them|this|these|those)( [\w-]+)?,? (over the counter|(at|from) (any|the|a|your) (pharmacy|chemist|drugstore|supermarket)))(?!(?<=buy) ([\w-]+ ){1,3}(at|from) (any|the) \w+)"
                  r"(?!(?<=take) (it|them|this|these|that) with or without)")
