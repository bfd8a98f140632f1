"""The regular expressions behind services.gsd.rules, one per form that marks (or only
looks like) a speech act. Text reaching them is already normalised (rules.normalise):
lower case, fillers and restarts dropped. Pure: no I/O."""
from __future__ import annotations

import re

# physical / procedural / treatment actions a listener can be told to do
ACT = (r"(breathe|take|lie|lay|sit|stand|raise|lift|push|pull|squeeze|grip|grab|follow|look|point|open|"
        r"close|shut|bend|straighten|turn|roll|relax|cough|swallow|stick|put|hold|keep|walk|touch|show|"
        r"move|rest|lean|pop|slip|hop|jump|step|cross|spread|make|wiggle|curl|tilt|blow|sniff|press|"
        r"kick|come|drink|eat|avoid|stop|use|apply|rub|wash|remove|undo|pull|lower|extend|flex|rotate|"
        r"tuck|shrug|smile|puff|clench|stretch|squat|tap|cover|stay|drop|let|pinch|pick|place|get|"
        r"try|give|bring|say|stretch|shake|wriggle|spit|inhale|exhale|hop|reach|resist|pee|wee|"
        r"undress|unbutton|book|call|continue|start|increase|reduce|cut|check|measure|wear|sleep|"
        r"chew|gargle|flip|scoot|shuffle|tense|clench|arch|rock|nod|blink|stick|go|"
        # care, treatment and appointments
        r"space|swing|build|change|copy|leave|remember|send|fill|twist|ditch|test|count|repeat|tighten|pat|"
        r"kneel|budge|suck|rinse|uncross|circle|draw|write|arrive|wait|spell|sip|shower|bathe|elevate|ice|"
        r"wrap|soak|dry|clean|massage|pace|jog|swim|cycle|weigh|note|track|log|collect|phone|ring|text|restart|seek|isolate|"
        r"email|contact|visit|attend|return|fast|limit|quit|switch|swap|add|mix|dissolve|crush|spray|insert|"
        r"inject|hum|whistle|read|copy(?! forward)|wiggle|refrain|waggle|splay|abduct|grasp|release|uncurl|bounce|hunch|slump|"
        r"straighten|tip|rise|climb|squeeze|drink|empty|skip|finish|complete|stop|sign|breath|exercise|"
        r"practise|practice|aim|monitor|record|bring|dab|cleanse|moisturise|moisturize|keep|stay|ask|"
        r"show|throw|catch|kneel|roll|keep|treat|set|register|lose|head|seal|whisper|run|screw|slide|fold|stare|"
        r"ease|lock|cup|hug|watch|hang|offer|dress|self-refer|palpate|self-isolate|self isolate|quarantine|dial|seek|grab|perch|resist|bite|upload|isolate|prop|"
        r"face (the|your|me|away|towards|forwards?|down|up|this|that|left|right)|download|squirt|hook|click|unmute|mute|"
        r"pass (the|your|it|this|that)|steer clear|plug|unplug|scroll|zoom|angle|tilt|"
        r"hover|dip|bathe|dab|pump|prime|shake|unscrew|peel|stick|clip|strap|fasten|loosen|reapply|top up|wean|"
        r"taper|titrate|alternate|hand (this|that|these|those|it|them|the)|share (your|the) screen|"
        r"march|shout|poo|refer yourself|label|do (your best|what feels (good|right|comfortable|ok|okay)))")
LEAD = (r"^(?:(?:ok(?:ay)?|alright|all right|right|so|now|and|then|good|great|lovely|perfect|brilliant|"
         r"fine|well|next|first of all|first|firstly|secondly|finally|also|again|just|please|gently|slowly|yeah|yes|"
         r"no|oh|excellent|thank you|thanks|sir|madam|for me|maybe|i would say|i'd say|sort of|kind of|so like|sure|"
         r"for (this|the) (next |last |first )?(bit|part|one|test|movement)|this time|for now|please do|definitely|"
         r"absolutely|straight away|right away|you know|as well|otherwise|basically|additionally|certainly|sure thing|of course|no problem|"
         r"kiddo|buddy|sweetheart|sweetie|darling|mate|champ|my love)[,.!]?\s+)*")
# a direction after "but" or "actually" ("but keep working on it", "actually, don't go"); not for grants:
# "but yeah, you can take them" directs
LEAD_BUT = LEAD.replace("|no problem|", "|no problem|but|actually|")
assert LEAD_BUT != LEAD, "LEAD_BUT: the anchor word left LEAD"
# a bare "go ahead" / "sorry, go ahead" from a clinician hands the patient the turn; "yes, go ahead" grants
_BARE_GO = (r"(?!(?:(?:ok(?:ay)?|alright|all right|so|and|sorry|right|now|well|oh|then|please)[,.!]?\s+)*(?:you can )?"
            r"go (?:right )?ahead\b(?:\W+(?:sorry|then|please))*\W*$)")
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
YOU_CAN = re.compile(r"^" + _BARE_GO + LEAD + r"(?:(?:but|or)\s+)?(?:how about if you (just )?|you can (just |also |then |go ahead and |keep on |carry on |continue )?"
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

MAY_I = re.compile(r"\b(may|can|could|might|shall) (i|we)(?: just| quickly| please| now| also| then| [a-z]+ly(?=,)|,)* "
                    r"(have a (quick |little |closer )?(look|listen|feel|peek)|take a (quick |little |closer )?(look|"
                    r"listen|feel|peek)|examine|feel|listen|look (at|in|inside|into)|press|touch|take (your|some|a) "
                    r"(blood|temperature|pulse|swab|sample|photo|picture)|do (a|an|the|some) (quick |brief )?(exam|"
                    r"physical|examination|test|swab|check)|record|refer|share|speak to (your|the)|talk to (your|the)|"
                    r"put (a|the|this|some)|give you|start you|move your|lift your|bend your|use (the|this|a)|pop|weigh|"
                    r"measure|shine|tap|test your|check your (chest|tummy|blood pressure|pulse|ears|throat|reflexes|"
                    r"eyes|feet|skin|knee|back|heart|breathing)|go ahead|proceed|carry on|continue|start the|"
                    r"come in|sit in|inject|vaccinate|operate|scan)\b")
_Q_SUBJ = r"(is it|would it be|will it be|is that|would that be|is everything|are we)"
_OK_WORD = r"( alright| all right| ok| okay| fine| good| cool)( with you)?"
# "is it / it's ok if i ..." asks; a bare "to" asks only as a question ("it's fine to take the ibuprofen" advises)
OK_IF = re.compile(r"\b(" + _Q_SUBJ[:-1] + r"|it's|that's)" + _OK_WORD + r"( if (i|we)| for (me|us|my \w+|the \w+|"
                   r"our \w+|a \w+|him|her|them|(dr|doctor|nurse) \w+|one of (my|our) \w+) to)|" + _Q_SUBJ + _OK_WORD
                   + r" to(?! (meet|see|hear|know|be|have you|talk to you)\b))\b")
MIND_IF = re.compile(r"\b(do|would|will) you mind if (i|we)\b|^(?:(?:so|okay|ok|alright|right|well|now)[,.]?\s+)*if you don't mind,? "
                     r"(i'm|i'll|i'd|i will|i am|we'll|we're)\b")
HAPPY = re.compile(r"\b((are|would|will|do|is) (you|you both|you two|both of you|everyone|everybody|we all|your (mum|mom|dad|mother|father|husband|wife|partner))( still| now)?"
                    r" (be |feel )?(happy|ok|okay|alright|all right|comfortable|fine|"
                    r"agreeable|willing|content|in agreement)( for me| for us| for (dr|doctor|nurse|my colleague|my student|the students?|a student|him|her|them|(this|that|it) to|[a-z]+ to (sit|join|stay|watch|listen|observe|examine|come))\b| (to|with) (me|us) [a-z]+ing\b| with me| with us| if i| if we| with (that|this|"
                    r"the|an|a|having|being|going)| to (go ahead|proceed|have|let|be examined|try|take|start|see|"
                    r"continue|carry on|be referred|get|show)| (showing|letting|having|being))|"
                    r"(we're|we are|are we) (ok|okay|alright|all right|good) to|"
                    r"happy to (go ahead|proceed|continue|carry on)\b|"
                    # a relative answering for the patient: "she's happy to have the injection", "mum's fine with you having a look"
                    r"\b(he's|she's|they're|they are|[a-z]+'s) (fine|happy|okay|ok|alright) (with you [a-z]+ing|for you to|to have)\b)")
PERMISSION = re.compile(r"(?<!withdraw )(?<!withdrawing )\b(your (permission|consent|verbal consent)|give (me )?(your )?(permission|consent)|"
                         r"consent (to|for)|permission (to|for)|do i have your|agree to (have|having|be|us|me|"
                         r"the|this))\b")
TAIL_OK = re.compile(r"(if (that's|that is|it's|it is|thats|that'd be|that would be) (ok|okay|alright|all right|"
                      r"fine|good)|if you('re| are)? (ok|okay|happy|comfortable|alright|fine) with (that|it|this)|"
                      r"if you don't mind|if that suits you|if you'll let me|with your permission)\W*$")
GRANT = re.compile(r"^(?!no\b)" + _BARE_GO + LEAD + r"(go ahead|go right ahead|by all means|you may(?=\W*$)|yes you can|"
                    r"of course you can|course you can|that's fine,? go ahead|sure,? go ahead)\b(?! and)(?! with)"
                    r"(?!,? (and )?(just )?" + ACT + r"\b)")
ASK_OK_END = re.compile(r"(is that|would that be|is this|that|will that be|does that sound) (ok|okay|alright|all right|"
                         r"fine|good)( with you| for you| by you| to you)?(,? \w+)?( before (i|we) (begin|start|carry on|go "
                         r"ahead|do (it|this|that)))?(\? (i'll|it'll|it will|i will|this will|this won't|it won't|it shouldn't|it should) [^?]*)?\W*$"
                         r"|\bthat sound (ok|okay|alright|all right|fine|good)( with you| for you| by you| to you)?\?\W*$")
# "i'd like to have a look in your ears, okay?" (also "..., ok." and "... ears okay?" as transcribed)
OKAY_END = re.compile(r"(,? (ok|okay|alright|all right|yeah)(,? (buddy|mate|love|sweetheart|darling|kiddo|champ))? ?\?( (it|this|that) (doesn't|won't|will not|shouldn't) [^?]*)?|, (ok|okay|alright|all right)\.?)$")
EXAM_PLAN = re.compile(r"\b(let me|let's|i'm going to|i'm gonna|i'll|i (do )?want to|i'd like to|i just want to|i wanna|i'm just going "
                        r"to|i'm just gonna)( just| quickly| now| gently| carefully| go ahead and| go ahead,)* ((tell )?dax( a little( bit)?)? about you|examine|have a (quick |little )?(look|"
                        r"feel|listen|peek)|(push|pinch|tap|bend|lift|move|test) (against |on )?(your|his|her|the skin)|give (you )?(the|your|an|a) (injection|jab|vaccine)|take (some |a little )?blood|take a (quick )?(look|listen)|feel|listen|press|(pop|put|place|wrap|slip) (this|these|it|(this|the|a) (little |small )?[\w-]+) (on|onto|around|under|in|over) (your|his|her)|take (the|this|your|his|her) [\w-]+ off|shine a (light|torch)|clean (this|that|the|your|it)|swab (your|the|his|her)|numb (this|that|the|your|it)|check (out )?(his|her)|check (out )?your|be (listening|checking|examining|feeling|pressing)|"
                        r"do (a|my|your) (quick )?(physical )?"
                        r"(exam|physical|examination))\b"
                        # "i'll just have a look over your blood results, okay?" reviews results: nothing is done to the patient
                        r"(?! (at|over|through) (some of |all of |a few of )?(your|the|these|those|his|her) (vital|vitals|labs?|results?|"
                        r"x-?rays?|scans?|bloods?|blood (work|tests?)|chart|notes|records?|images?|echo|ecg|ekg|mri|ct|numbers|readings)\b)")
HOW_CAN = re.compile(r"\bhow (far|long|much|many|often|well|easily|quickly)( \w+){0,4} (can|could|do|would|did) you\b")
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
PLAN = re.compile(r"\b(i'm|i am|i'll|i will|we're|we are|we'll|we will|i'm just|i'm gonna|i'd like to|let me|"
                   r"let's|i want to|i need to|i'm now going to|i'm going to now)( just| now| quickly| also)*"
                   r"( going to| gonna)?( just| now| quickly| also)* (listen|examine|check|have|take|feel|look|"
                   r"do|refer|send|prescribe|order|arrange|write|book|start|test|press|measure|ask|see|give|"
                   r"put|pop|shine|tap|run|get a|get some|get the|organise|organize|pass)\b")
AUX_Q = re.compile(r"^(?:(?:ok(?:ay)?|and|so|right|now|alright)[,]?\s+)*(does|do(?! (the|a|some|this|that|it|your|ten|"
                    r"both|these|those|them|five|three|exactly)\b)|did|has|have(?! (a|an|some|sips|another|nothing|plenty|"
                    r"one|two|more|someone)\b)|had|is|are|was|"
                    r"were|any|how(?! about if you)|what|when|where|why|which|who|whereabouts|anything)\b")
WHEN_YOU = re.compile(r"\b(when|if|whenever|after|while) you (\w+ )?" + ACT)
# "date on birth": what ASR made of "date of birth" in the demo
INFO = re.compile(r"(?<!with your )(?<!with your name and )\b(name|date (of|on|a|and) birth|birth ?date|address|(phone|contact|mobile|telephone) number|postcode|"
                  r"next of kin|your email|email address|contact details|nhs number|occupation|your age|how old)\b")
DEVICE = re.compile(r"^(?:(?:ok(?:ay)?|um|uh|so|and|hey)[,]?\s+)*(?:(computer|alexa|siri|dax|dragon|system|google|dictation|note,? patient|patient (has )?(consented|agreed|declined)|"
                     r"assistant|printer)\b|(pull up|bring up|open up|open) (the|his|her|their) (?!(sore|"
                     r"painful|bit|area|spot|place|part|rash|wound|lump|other|good|bad|left|right|mouth|eyes?|hands?|fists?) )|"
                     r"show me (the|his|her|their) ([\w-]+ )?(last|latest|previous|recent|most recent|chart|notes?|results?|scans?|"
                     r"x-rays?|xrays?|labs?|images?|file|records?|letter|reports?|ecg|mri|ct|bloods?|films?|imaging)\b)")
UNDERSTAND = re.compile(r"(does (that|this|it|everything) (all )?make sense|do you understand|is (that|this) clear|"
                         r"any questions(?!,? or (does|would) (that|this) sound)|(?<!how )does that sound(?! (like )?(ok|okay|alright|all right|fine|good|(a|an) (good|ok|okay|reasonable|fair|decent) plan)\b)|have you got that|you with me|are you following|"
                         r"do you follow|that make sense)")
#: "call us if you have any questions": the questions are when to get in touch, not a check of understanding
CONTACT_QUESTIONS = re.compile(r"\b(call|ring|phone|contact|get in touch( with)?|give (us|me) a (call|ring|bell))( us| me| the (surgery|clinic|office))?"
                               r"( back)? if you (have|think of|'ve got|'ve) any (other |more |further )?questions|"
                               r"\bif you (have|think of|'ve got|'ve) any (other |more |further )?questions( or concerns)?,? (just |please |do )?"
                               r"(call|ring|phone|contact|get in touch|give (us|me) a (call|ring|bell))\b")
THIRD = re.compile(r"^(?:(?:ok(?:ay)?|so|and|right)[,]?\s+)*(nurse|sister|doctor|dr|"
                    r"your (mum|mom|dad|wife|husband|partner)|can someone|could someone)\b|"
                   r"\b(can|could|would) you (please |just )?(ask|tell) (him|her|them|mum|dad|the patient)( if| whether| how| what| when| where| about)\b|"
                   r"\b(can|could) you (please |just )?(grab|fetch) me\b|\b(can|could) you (please |just )?draw up\b|"
                   r"\b(can|could) you (please |just )?pull up (his|her|their|the)\b")

# permission asked in forms the narrow patterns above miss: "ok if i take a look?", "you don't mind me
# having a look?", "would you like me to call your son?", "would you let me press on it?"
ASK_PERM = re.compile(
    r"(^(?:(?:so|and|right|just|um|now)[,]?\s+)*(ok|okay|alright|all right)( with you)? (if (i|we|my|the|one)\b|to) |"
    r"\b(you|you're|you are|are you)( be)? (alright|all right|ok|okay) (if|for me to|with me)\b|"
    r"\b((do|would|will) )?you (don't )?mind (me|my|us|him|her|them|if|one of|the \w+ (examining|doing|taking|sitting|"
    r"joining|watching|staying))\b(?! asking\b(?! (the|a|my|one of|our) \w+ to\b))|^(?:(?:so|and|right|just|um|okay|ok)[,]?\s+)*mind if (i|we)\b|"
    r"\bwould you agree to\b|\b(am i|are we) (ok|okay|alright|all right|fine) to\b|"
    # "if you don't mind i'd like to check your reflexes" heading a long turn of findings: its main act is the ask
    r"\b(if (it's|that's|it is) (ok|okay|alright|all right) with you|if you don't mind),? (i|we)('d| would) like to\b|"
    # a bare "would you like that?" after an offer
    r"^(?:(?:okay|ok|so|and|well)[,.]?\s+)*would you like that\W*\?\W*$|"
    # "should we start?", "shall we get started?": agreement to begin what is done with the patient
    r"^(?:(?:so|and|right|okay|ok|alright|well)[,]?\s+)*(shall|should) we (just )?(start|begin|get started|make a start)\W*\?$|"
    r"\b(would you|you'd) (be open to|be up for|be keen (on|to (try|give|have|start))|be interested in (trying|having|starting|giving|getting|being|seeing|"
    r"speaking|joining|a|an|the|some)|want to (try|go ahead|do|have|get|start))\b|\bdo you want to (go ahead|try|get|have|start)\b|"
    r"\bis that something you('d| would) (want|like|agree to|be (ok|okay|happy|comfortable|alright|all right) with)\b|\bwould that work for you\b|\bif you('d)? (want|like)( it| to)?[,]? "
    r"(i|we) (can|could)\b(?! (talk|discuss|chat|go over|speak|come back to|print|grab you|get you (a|some)|make you|write (it|that|them|this) down|(send|give) you (a|the|some) (link|leaflet|information|info|number)))|"
    r"\b((i|we) can|i'm happy to|i'd be happy to|we're happy to) (?!(talk|discuss|chat|speak|print)\b)\w+ "
    r".{0,50}\bif you('d)? (want|like)( it| that)?\b|\bwould you prefer (a|an|that|"
    r"me|us|to have|someone)\b|\bwould you like (someone|anyone|somebody) (else )?(present|here|with you|in the room)\b|"
    r"\b(are|would) you (be )?(still )?(good|okay|ok|alright) (with|for) (me|us|a|an|the|my|our)\b|"
    r"(?<!what )\b(would you like|do you want|would you prefer|shall i|should i) (me|us|them|him|her|someone|somebody|the nurse|the students?) to\b(?! (go over|explain|repeat|say|run "
    r"through|write (it|that|them) down)\b)|"
    r"\bshall (i|we) (just )?(go ahead|proceed|ask (the|your|a|one|someone)|get (the|a|an|your|that|this|those|these|some)|ring|call|contact|book|refer|examine|have a|take|do (the|a|an|it)|start you|"
    r"get you|put|give|send|arrange|pop|check your|listen|look at|try)\b|"
    r"\bwould you like (a|an|your|someone|anyone|somebody) (\w+ )?(chaperone|nurse|relative|to stay|to be|in the room|with you)|"
    r"(?<!always offer a )(?<!we offer a )(?<!normally offer a )(?<!as a )(?<!as the )(?<!you )(?<!to )\bchaperone\b(?! (present|offered|was|is|will be)\b)|\bwould you like one\b|"
    r"\b(would|will) you (let|allow) (me|us)\b|\bwould you consider\b|how would you feel about\b|"
    r"\b(are|would|will|do) you (be |feel )?(happy|comfortable|willing|agreeable|content) (for (me|us|him|her|them|the|your|"
    r"one|a|an|my|our)|to,? (actually |just |maybe |really )?,? ?(sign|go|have|be|let|start|try|proceed|continue|carry|take|"
    r"come|do|send|give|get|use|stay|see|speak|talk))\b|"
    r"(?<!said )(?<!said that )\byou('re| are) (happy|comfortable|okay|ok|alright) (for|with) (me|us)\b|"
    r"\b(is it|is that|would it be|it's) (ok|okay|alright|all right|fine) (with you( both| two| all)? )?if (the|a|an|my|our|he|she|they|one|"
    r"your|i|we|(dr|doctor|nurse) [a-z]+|[a-z]+ (has|does|takes|comes|sits|joins|stays|watches|examines|listens|looks|checks))\b|"
    r"(?<!(?<!thank) you )\b(can|could|may) (i|we)( just| quickly| also| please)* (turn on|switch on|use|give (it|you)|do (a|an|the|some)|"
    r"have a (gentle |quick |little )?(feel|look|listen|go)|numb|clean|draw|send|ring|contact|involve|bring (in )?(a|the|my|one)|"
    r"photograph|let (a|the|my|one)|have (a|the) (student|trainee|nurse|colleague))\b|"
    r"(?<!what )(?<!how )(?<!where )(?<!when )(?<!who )(?<!which )(?<!why )"
    r"(?<!(?<!thank) you )\b(can|could|may) (i|we)( just| possibly| quickly| also| please)* (?!(just|possibly|quickly|also|please|double|ask|get|have your|confirm|check your (name|date|"
    r"address|details|number)|check (that|this|it) with you|help|say|talk|go back|clarify|tell|explain|see (what|if|how)|make sure|recap|summari[sz]e|"
    r"call you|speak to you|start (by|with)|come back|move on|just check (that|what|when|whether|if)|take (your|a) (history|"
    r"name|details)|be|do anything|offer|go through|run through|begin|start off|double check|just double|drive|drink|"
    r"eat|go on|go back|exercise|swim|fly|work|shower|still|come off|stop taking|take (it|them|these|this)|have (a|some) "
    r"(drink|bath|shower)|travel)\b)[a-z]+|"
    r"^(?:(?:so|and|right|just|um|okay|ok|then)[,]?\s+)*(happy|okay|ok|alright|comfortable) for (me|us)\b|"
    r"^(?:(?:so|and|right|okay|ok|um|yes|please)[,]?\s+)*(may|can) i,?( please)?\W*\?\W*$|\byou agree( with (this|that|it))?\W*\?\W*$|\bno problem for you\W*\?|"
    r"\b(would you|will you|if you'd|if you would) (permit|allow|let) (me|us)\b|\b(you|you'd) (might |would )?be (happy|comfortable|okay|ok) (with|for) (me|us)\b|"
    r"\b(is it|is that) (ok|okay|alright|all right|fine) (i|we) (take|do|have|check|examine|look|pop|put|give|listen)\b|"
    r"^(?:(?:so|and|right|okay|ok|just|now)[,]?\s+)*(a )?quick (look|listen|feel|check|peek) (in|at|of|to|on)\b.*\b(yeah|okay|ok|alright)\W*\?\W*$|"
    r"\b(are|would|will) you (be )?(okay|ok|alright|comfortable) (with|being|doing|switching|having|for (your|the|him|her))\b|"
    r"\bwould you like (to (have|try|start|go ahead|be (referred|put on|added to|seen|booked|started)|see|speak|get)|a (referral|prescription))\b|"
    r"\bhow do you feel about (that|this|trying|starting|going|having|being|us|me)\b|would that be something you|"
    r"\bwith your (okay|ok|say-so|blessing)\b|\b(student|trainee|registrar|observer)s?\b.*\b(is that|would that be) "
    r"(ok|okay|alright|all right|fine)|\brecord(ed|ing|s)?\b.*\b(is that|would that be|are you) (ok|okay|alright|all right|"
    r"fine|happy|comfortable)\b)")
TAIL_OK2 = re.compile(r"\b(if (that's|that is|it's|it is|thats) (ok|okay|alright|all right|fine)( with you| by you| for you)?|"
                       r"if you('re| are)? (ok|okay|happy|comfortable|alright|fine|agreeable)( with (that|it|this))?(?! to\b(?!\W*$))(?!,? you (can|could|may|might)\b)|if you're up for (that|it|this)|if you (don't|do not) object|if you have no objections?|"
                       r"if you agree|if that works for you|if you('re| are) open to (that|it|this|the idea|trying)|if (this|that|it) sounds (good|ok|okay|alright|all right)( to you)?|if you're in agreement|if you are in agreement|if you don't mind(?! (me )?(asking|saying|telling|sharing))(?!,? (it's|it is|it was|that's|that is|there's|there is|you've|you have|you're|you are|you were)\b)|"
                       r"with your (permission|consent|agreement))\b|,? (would|do) you mind\W*$|\bif you('d| would) rather\W*$|,? or would you rather (not|i didn't|we didn't)\W*\??\W*$|"
                       r"^(?:(?:so|and|okay|ok|well)[,]?\s+)*if you('d| would) rather,? (i|we) (can|could)\b|"
                       # "..., is that alright with you", "..., how does that sound to you?", "..., would you like that?"
                       r"\bis (that|this) (ok|okay|alright|all right|fine) with you\W*$|,? how does (that|this) sound( to you)?\W*\?\W*$|"
                       r",? would you like that\W*\?\W*$|,? does (that|this) sound (ok|okay|alright|all right|fine|good|reasonable)( to you| for you| with you)?\W*\?\W*$|"
                       # "..., or does that sound like a fair plan?" at the end of a proposal
                       r"\bdoes (that|this) sound like (a|an) (good|ok|okay|reasonable|fair|decent) plan( to you| for you| with you)?\W*\?\W*$|"
                       # said on its own after a proposal: "is that ok with you?", "would that be alright?", a bare "is that ok?"
                       # (two blind labellers read 8 of 10 bare ones on the dev splits as asking agreement)
                       r"^(?:(?:okay|ok|so|and|right|um|alright)[,.]?\s+)*((is|would) that be|is that) (ok|okay|alright|all right|fine)"
                       r"(( with you| by you| for you)(,? \w+)?\W*$|\s*\?\W*$)|"
                       r"^(?:(?:okay|ok|so|and|right|alright|now|well|yeah|yes)[,.]?\s+)*does that sound( like)? (ok|okay|alright|all right|fine|"
                       r"good|a good plan)( with you| to you| for you)?(,? [a-z]+)?\W*$|"
                       r"^(?:(?:okay|ok|so|and|right|alright|now|well)[,.]?\s+)*(that )?sounds?( like)? (ok|okay|alright|all right|fine|good|"
                       r"a good plan|a plan)( with you| to you| for you)?\?\W*$|"
                       r"^(?:(?:okay|ok|so|and|right|alright|now|well|yeah)[,.]?\s+)*how does (that|this) sound( to you)?\?\W*$|^(?:(?:okay|ok|so|and|right|um)[,.]?\s+)*would that be (ok|okay|"
                       r"alright|all right|fine)(,? \w+)?\W*$")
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
# a first-person plan of any action, for "<plan>, is that alright?"
FP_PLAN = re.compile(r"\b(i'd like to|i would like to|i'm going to|i'm gonna|i'll|i will|we'd like to|we'll|we will|"
                      r"we're going to|i want to|i need to|let me(?! know\b)|i'd just like to|the plan is|we could|i could|i can|"
                      r"we can|i'd like us to|can i|could i|may i|before (i|we)|(he|she|they|we)('ll| will|'d| would)? (need|needs|usually|"
                      r"normally|have to|has to|should)|we('d| would) (usually|normally|also|just))\b")
GRANT2 = re.compile(r"^" + _BARE_GO + LEAD + r"(?:(yes|yeah|yep|sure|of course|no problem|absolutely|certainly|fine|go on)[,.!]?\s+"
                     r"(that's (absolutely |totally |perfectly )?(fine|ok|okay|alright)[,.]?\s*)?(you can(?! (sit|stand|get|lie|pop|put) (up|down|back|dressed|your)\b)|go ahead|go on|"
                     r"go for it|do it|carry on|press away|i'm (happy|ok|okay|fine|alright) (for|with|to)|"
                     r"i don't mind|i give|the \w+ can)|go for it|i give (my |you my )?(permission|consent)|"
                     # "of course, examine whatever you need to", "yep, happy for you to send it", "fine by me"
                     r"(?:(yes|yeah|yep|sure|of course|absolutely|certainly|no problem|fine|no|that's fine|that's okay|"
                     r"that's ok|that's alright)[,.!]?\s+)+(that's (fine|okay|ok)[,.]?\s+)?(feel free to|(i'm )?happy for (you|him|"
                     r"her|them|the \w+) to|you can (send|share|record|film|photograph|have a look|look)|i don't mind (the|a|an|you|him|"
                     r"her|them|my|it|that|students?)\b|(examine|record|film|share|send|photograph) (it|this|that|whatever|away|"
                     r"them|me)\b)|^(fine|okay|ok) by me\b|(that's|that is) (fine|ok|okay|alright) (by|with) me\W*$|"
                     r"you're (more than |very |most )?welcome to (record|video|film|photograph|take a (photo|picture|video)|bring|have (someone|your))\b|"
                     r"i don't mind( at all)?[,.]? (go|you)|i'm (happy|okay|ok|fine) (for you|with you|for him|for her|to have)|"
                     r"(of course|course|yes|yeah|sure)[,]? (doctor|doc|nurse)?[,]? ?(go ahead|you can(?! (sit|stand|get|lie|pop|put) (up|down|back|dressed|your)\b))|"
                     r"(yes|yeah|sure|of course)[,]? (he|she|they) can (have|get|do|go ahead)\b|"
                     r"(that's|it's) (fine|okay|ok|alright)[,]? (the|my) \w+ can|(that's|it's) (absolutely|totally|perfectly|completely) (fine|okay|ok|alright)[,.]? "
                     r"(go ahead|go for it|carry on|feel free)|(yes|yeah|sure)[,]? you can \w+ (me|my|it|her|him|them)\b|"
    r"((yes|yeah|sure|ok|okay|mm|no|alright)[,]? )+(that's |it's )?((absolutely|totally|perfectly) )?(fine|okay|ok|alright)?[,]? ?"
    r"you can (examine|have|talk|share|do|go|leave|look|take|call|record|use|press|move|stay|check|speak|tell|send|refer)\b|"
    r"((yes|yeah|sure|ok|okay|no|of course|no problem|sure thing|absolutely|certainly)[,]? )+((that's|it's) ((absolutely|totally|perfectly|completely) )?(fine|okay|ok|alright)[,]? )?"
    r"(he|she|they|(your|the|my) (husband|wife|partner|mum|mom|mother|dad|father|son|daughter|friend|carer|sister|brother|"
    r"nurse|colleague|student)) can (absolutely |certainly |definitely |of course |still )?(stay|come in|come with|be in|be here|"
    r"be present|sit in|join|watch|remain)\b|"
    r"((yes|yeah|sure|ok|okay|no)[,]? )+(that's|it's) ((absolutely|totally|perfectly) )?(fine|okay|ok|alright)"
    r" with me( \w+)?[.!]?$)")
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
# someone else's direction reported, or what people usually do: "they said to take two", "most people take it at night"
REPORTED = re.compile(r"\b((they|he|she|the leaflet|the label|the packet|the box|the doctor|the nurse|the pharmacist|"
                       r"the physio|the consultant|your gp|the gp|most people|some people|a lot of people|people|someone)"
                       r"( \w+)? (said|says|told|tell|usually|often|normally|prefer|take|use|find|put|recommended)|"
                       r"(she|he|they) (was|were) (instructed|told|advised|asked) to|"
                       r"(did|have|has) (they|he|she|anyone|someone|the \w+) (tell|told|ask|asked|say|said|advise|advised|"
                       r"recommend|recommended))\b")
DEVICE2 = re.compile(r"^(?:(?:ok(?:ay)?|um|uh|so|and|hey|please)[,]?\s+)*((stop|start|pause|end|resume|finali[sz]e|save|sign|"
                      r"begin|open|close)( the| a| a new| this)? (dictation|recording|note|encounter|scribe|transcription|"
                      r"template|order|prescription|visit)|(add|change|insert|delete|update|amend|remove)( \w+){0,3} "
                      r"(plan|diagnosis|template|note|problem list|medication list|allerg\w+|record|chief complaint|history|hpi|"
                      r"assessment|exam|impression)|note to self|(insert|paste|use) (the )?(smart ?|dot ?)?(phrase|template)|"
                      r"(insert|paste) (the|a|his|her|their) ([\w-]+ ){0,2}(paragraph|section|text|instructions)|.*\bcopy and paste\b|"
                      r"(put|mark|enter|record|document|chart|code) (that|it|this) (in |down )?as|correct (that|it) to|"
                      r"use ((my|the|our) )?([\w-]+ ){0,4}template|use (the |my )?(last|previous) (visit|note|exam)|(please |also )*(note|add) (that|the following)|.*\bthe following changes|"
                      r"(just )?put (down )?that (he|she|they|the patient|patient)|use (the )?review of (systems|symptoms)|(please )?(put|add|document|note)( that| this| it)? (under|in) (the )?"
                      r"(interval history|history|hpi|assessment|plan|ros|review of systems|physical exam|impression|note))\b")
# "can you walk without pain?", "could you get out of bed this morning?": an ability, not a direction
ABILITY = re.compile(r"\b(what|which|how|where|when)( \w+){0,2} (would|could|can|"
                      r"will) you\b|"
                      r"^(?:(?:ok(?:ay)?|and|so|right|now|alright|um)[,]?\s+)*(can|could|are) you(?! show me\b)( still| even| actually)?"
                      r"( able to)? \w+\b.*\b(without(?! (moving|bending|lifting|letting|turning|holding)\b)|at home|at all|on your own|by yourself|in time|anymore|any more|"
                      r"properly|normally|this morning|first thing|yesterday|after the|since|these days|recently|when (you're|you are|it's|it is|it gets)"
                      r" \w+|or (do|does|is|are|did) (you|it|they|that|this))\b|\b(can|could) you \w+ (your|the|it|them|that)( \w+)? (okay|ok|alright|all right|fine|"
                      r"normally|properly)\W*$|"
                      r"\b(would you be|are you|were you) able to\b(?!.*\bfor me\b)|"
                      r"\b(can|could) you (just )?(tell me (in your own words )?(how|what|when) you('re| are|'ll| will) (going to |gonna )?(take|use|do)|remember|recall|spell|let me know|give me (a|an|your) (contact|number|idea|"
                      r"rough|sense|score)|say (a bit|roughly|more|how|what|when)|keep (fluids|food|anything|it) down|go over|"
                      r"try to remember|run (me )?through|repeat (that|it)|say (that|it) again|read me (what|the))\b|\bwould you say\b|^(?:(?:and|so|okay|ok)[,]?\s+)*do (the|your) \w+ (make|go|feel|"
                      r"get|hurt|cause|seem|look|work|help|stop|keep|ache|swell|tingle|burn|itch|change|turn)\b")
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
